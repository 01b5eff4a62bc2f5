# The keyboard layout and the fingering fallback (solver/keyboard.h, solver/fingering.h).
ph_add_test(solver_keyboard_test keyboard_test.cpp LIBS ph_solver)
ph_add_test(solver_fingering_test fingering_test.cpp LIBS ph_solver)
ph_add_test(solver_fingering_corpus_test fingering_corpus_test.cpp LIBS ph_solver)

if(PH_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(fingering_benchmark fingering_benchmark.cpp)
  target_link_libraries(fingering_benchmark PRIVATE ph_test_util ph_solver benchmark::benchmark)
  ph_target_defaults(fingering_benchmark)
endif()
