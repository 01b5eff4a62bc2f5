# Solver tests: model and kinematics, IK methods, allocation-free inner loop, and the IK benchmark.
ph_add_test(solver_test arm_model_test.cpp kinematics_test.cpp ik_test.cpp LIBS ph_solver)
include(${CMAKE_CURRENT_LIST_DIR}/fingering.cmake OPTIONAL)
include(${CMAKE_CURRENT_LIST_DIR}/motion.cmake OPTIONAL)
include(${CMAKE_CURRENT_LIST_DIR}/thurstone.cmake OPTIONAL)
# Its own program: it replaces the global operator new to count heap allocations.
ph_add_test(solver_allocation_test ik_allocation_test.cpp LIBS ph_solver)

if(PH_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(ik_benchmark ik_benchmark.cpp)
  target_link_libraries(ik_benchmark PRIVATE ph_solver benchmark::benchmark)
  # The Orocos KDL tree solver as the peer (Debian liborocos-kdl-dev; scripts/setup.sh).
  find_package(orocos_kdl QUIET)
  if(orocos_kdl_FOUND)
    target_include_directories(ik_benchmark SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
    target_link_libraries(ik_benchmark PRIVATE ${orocos_kdl_LIBRARIES})
    target_compile_definitions(ik_benchmark PRIVATE PH_HAVE_KDL)
  endif()
  ph_target_defaults(ik_benchmark)
endif()
