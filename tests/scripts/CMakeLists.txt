# Shell-driven tests of scripts/: the movie assembly and the Slurm submission.
add_test(NAME make_movie_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/make_movie_test.sh)
set_tests_properties(make_movie_test PROPERTIES LABELS "scripts" TIMEOUT 120)

# A real single-node Slurm started by the test (root only; skipped elsewhere unless CI=true):
# four 32x18 frames of `pianohands render` in two array tasks, then the movie.
add_test(NAME slurm_render_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:pianohands> 4
                 --preset test --resolution 32x18 --spp 1 --frames 1-4)
set_tests_properties(slurm_render_test PROPERTIES LABELS "slurm;slow" TIMEOUT 180
                                                  SKIP_RETURN_CODE 77)

# A disk that fills up: a 300 kB tmpfs as the output folder (root only).
add_test(NAME disk_full_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/disk_full_test.sh $<TARGET_FILE:render_job_driver>)
set_tests_properties(disk_full_test PROPERTIES LABELS "scripts" TIMEOUT 60 SKIP_RETURN_CODE 77)

# raytrace's EXR and PNG writers on a full disk: the PNG must not be left truncated (root only).
add_test(NAME image_disk_full_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/image_disk_full_test.sh
                 $<TARGET_FILE:pianohands> ${PROJECT_SOURCE_DIR})
set_tests_properties(image_disk_full_test PROPERTIES LABELS "scripts" TIMEOUT 60
                                                     SKIP_RETURN_CODE 77)
