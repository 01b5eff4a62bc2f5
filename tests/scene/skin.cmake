# Skin weights and skinning (issue 5): tests, and the skinning benchmark.
ph_add_test(scene_skin_weights_test skin_weights_test.cpp LIBS ph_scene)
ph_add_test(scene_skinning_test skinning_test.cpp LIBS ph_scene)
# On the real arm meshes: builds both arms' meshes and skins 400 poses.
ph_add_test(scene_skin_body_mesh_test skin_body_mesh_test.cpp LIBS ph_scene LABELS slow)
if(PH_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(scene_skinning_benchmark skinning_benchmark.cpp)
  target_link_libraries(scene_skinning_benchmark PRIVATE ph_scene benchmark::benchmark)
  ph_target_defaults(scene_skinning_benchmark)
endif()
# A tool, not a test: renders the skinned real hand in a flexed pose to look at the weights.
add_executable(scene_skin_still skin_still.cpp)
target_link_libraries(scene_skin_still PRIVATE ph_scene)
ph_target_defaults(scene_skin_still)
