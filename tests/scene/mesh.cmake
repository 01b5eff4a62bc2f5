# The hand and arm meshes (issue 5): tests, a still renderer (a tool, not a test) and the
# build-time benchmark.
# Builds seven arms (about 4 s each on one core in release).
ph_add_test(scene_body_mesh_test body_mesh_test.cpp LIBS ph_scene LABELS slow)
ph_add_test(scene_body_mesh_parts_test body_mesh_parts_test.cpp LIBS ph_scene)
add_executable(scene_body_mesh_still body_mesh_still.cpp)
target_link_libraries(scene_body_mesh_still PRIVATE ph_scene)
ph_target_defaults(scene_body_mesh_still)
if(PH_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(scene_body_mesh_benchmark body_mesh_benchmark.cpp)
  target_link_libraries(scene_body_mesh_benchmark PRIVATE ph_scene benchmark::benchmark)
  ph_target_defaults(scene_body_mesh_benchmark)
endif()
