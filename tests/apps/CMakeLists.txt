# The pianohands program's own logic: frame lists, the resumable render job, the commands.
add_library(ph_apps_test_scene STATIC tiny_scene.cpp)
target_link_libraries(ph_apps_test_scene PUBLIC ph_render_job)
ph_target_defaults(ph_apps_test_scene)

add_executable(render_job_driver render_job_driver.cpp)
target_link_libraries(render_job_driver PRIVATE ph_apps_test_scene CLI11::CLI11
                                                nlohmann_json::nlohmann_json)
ph_target_defaults(render_job_driver)

ph_add_test(render_job_test frame_spec_test.cpp render_job_test.cpp
            LIBS ph_apps_test_scene PkgConfig::OIIO)
ph_add_test(render_job_kill_test render_job_kill_test.cpp LABELS slow)
target_compile_definitions(render_job_kill_test PRIVATE
                           PH_RENDER_JOB_DRIVER="$<TARGET_FILE:render_job_driver>")
add_dependencies(render_job_kill_test render_job_driver)

# The program's commands, run as a user runs them.
ph_add_test(midi_command_test midi_command_test.cpp LIBS ph_test_agreement)
target_compile_definitions(midi_command_test PRIVATE PH_PIANOHANDS="$<TARGET_FILE:pianohands>")
add_dependencies(midi_command_test pianohands)

if(PH_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(render_job_benchmark render_job_benchmark.cpp)
  target_link_libraries(render_job_benchmark PRIVATE ph_render_job benchmark::benchmark)
  ph_target_defaults(render_job_benchmark)
endif()

ph_add_test(render_command_test render_command_test.cpp LABELS slow LIBS PkgConfig::OIIO
            nlohmann_json::nlohmann_json)
target_compile_definitions(render_command_test PRIVATE PH_PIANOHANDS="$<TARGET_FILE:pianohands>")
add_dependencies(render_command_test pianohands)

# `pianohands compare`: the study's data, the metrics-only command, and (slow) eight renders with
# their clips through scripts/compare_clips.sh.
ph_add_test(compare_study_test compare_study_test.cpp LIBS ph_compare_study)
ph_add_test(compare_command_test compare_command_test.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(compare_command_test PRIVATE PH_PIANOHANDS="$<TARGET_FILE:pianohands>")
add_dependencies(compare_command_test pianohands)
ph_add_test(compare_render_test compare_render_test.cpp LIBS nlohmann_json::nlohmann_json
            PkgConfig::OIIO LABELS slow)
target_compile_definitions(compare_render_test PRIVATE PH_PIANOHANDS="$<TARGET_FILE:pianohands>")
add_dependencies(compare_render_test pianohands)

# `pianohands motion` then `pianohands metrics`: the file's metrics equal the in-memory ones.
ph_add_test(motion_metrics_command_test motion_metrics_command_test.cpp
            LIBS ph_solver ph_scores nlohmann_json::nlohmann_json)
target_compile_definitions(motion_metrics_command_test PRIVATE
                           PH_PIANOHANDS="$<TARGET_FILE:pianohands>")
add_dependencies(motion_metrics_command_test pianohands)
