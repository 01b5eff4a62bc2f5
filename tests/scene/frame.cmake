# The per-frame scene over the bundled excerpts, its golden frames and its benchmark.
ph_add_test(scene_frame_test frame_builder_test.cpp LIBS ph_scene LABELS slow)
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
