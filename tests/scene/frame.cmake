# The per-frame scene over the bundled excerpts, its golden frames and its benchmark.
# The bundled scores' motions and their skin in unplayed keys: the test bounds it, and
# scene_contact_noise (a tool, not a test) measures how far it moves with the shoulders moved
# by a nanometre.
add_library(ph_scene_library_contact STATIC library_contact.cpp)
target_link_libraries(ph_scene_library_contact PUBLIC ph_scene ph_test_util)
ph_target_defaults(ph_scene_library_contact)
ph_add_test(scene_frame_test frame_builder_test.cpp LIBS ph_scene_library_contact LABELS slow)
add_executable(scene_contact_noise contact_noise.cpp)
target_link_libraries(scene_contact_noise PRIVATE ph_scene_library_contact)
ph_target_defaults(scene_contact_noise)
# The tool itself: its per-frame list on the scale (one offset; the scale has 7 such frames,
# should it have none one day, point this at a score that still has some), and a bad option
# refused with the usage.
add_test(NAME scene_contact_noise_frames
         COMMAND scene_contact_noise --frames --offsets 0 c_major_scale)
set_tests_properties(scene_contact_noise_frames PROPERTIES LABELS slow PASS_REGULAR_EXPRESSION
                     "[0-9.]+ s (left|right): key [0-9]+, [a-z_]+.*, [0-9.]+ mm deep, [0-9]+ vertices")
add_test(NAME scene_contact_noise_usage COMMAND scene_contact_noise --no-such-option)
set_tests_properties(scene_contact_noise_usage PROPERTIES PASS_REGULAR_EXPRESSION
                     "usage: scene_contact_noise \\[--frames\\]")
add_executable(scene_frame_still frame_still.cpp)
target_link_libraries(scene_frame_still PRIVATE ph_config)
ph_target_defaults(scene_frame_still)
if(PH_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(scene_frame_benchmark frame_builder_benchmark.cpp)
  target_link_libraries(scene_frame_benchmark PRIVATE ph_scene ph_raytrace_test_scenes ph_test_util
                                                        benchmark::benchmark)
  ph_target_defaults(scene_frame_benchmark)
endif()
ph_add_test(scene_golden_test golden_frame_test.cpp LIBS ph_scene ph_test_golden LABELS slow)
# Motion blur of the per-frame scene (shutter steps, a blurred crop of the fastest finger).
ph_add_test(scene_frame_blur_test frame_blur_test.cpp LIBS ph_scene LABELS slow)
# The skin's contact with the keys it grazes.
ph_add_test(scene_key_contact_test key_contact_test.cpp LIBS ph_scene)
