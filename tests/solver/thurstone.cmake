# Thurstone Case V scaling of paired comparisons (solver/thurstone.h).
ph_add_test(solver_thurstone_test thurstone_test.cpp LIBS ph_solver)
# Repeated synthetic studies with 200 bootstrap resamples each: ~1 s in release, a minute
# under the sanitizers, hence `slow`.
ph_add_test(solver_thurstone_coverage_test thurstone_coverage_test.cpp LIBS ph_solver
            LABELS slow)

if(PH_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(thurstone_benchmark thurstone_benchmark.cpp)
  target_link_libraries(thurstone_benchmark PRIVATE ph_solver benchmark::benchmark)
  ph_target_defaults(thurstone_benchmark)
endif()
