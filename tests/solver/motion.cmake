# Notes to motion: key frames, key poses, Motion, key depression and metrics.
ph_add_test(solver_motion_test motion_test.cpp LIBS ph_solver ph_scores)
# The eight patterns on four bundled scores: about 4 s in a release build.
ph_add_test(solver_motion_library_test motion_library_test.cpp LIBS ph_solver ph_scores LABELS slow)

if(PH_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(motion_benchmark motion_benchmark.cpp)
  target_link_libraries(motion_benchmark PRIVATE ph_test_util ph_solver benchmark::benchmark)
  ph_target_defaults(motion_benchmark)
endif()
# The hand's clearance capsules: depth against brute force, the lifting step.
ph_add_test(solver_hand_clearance_test hand_clearance_test.cpp LIBS ph_solver)
