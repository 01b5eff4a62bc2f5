# Raytrace tests: analytic and statistical checks first, golden images last.
add_library(ph_raytrace_test_scenes STATIC test_scenes.cpp)
target_link_libraries(ph_raytrace_test_scenes PUBLIC ph_raytrace ph_test_util)
ph_target_defaults(ph_raytrace_test_scenes)

ph_add_test(raytrace_test
  sampler_test.cpp
  scene_test.cpp
  light_test.cpp
  image_io_test.cpp
  obj_loader_test.cpp
  render_test.cpp
  texture_test.cpp
  denoiser_test.cpp
  subsurface_test.cpp
  motion_blur_test.cpp
  bump_test.cpp
  LIBS ph_raytrace_test_scenes PkgConfig::OIIO)

# χ² tests of every BSDF and the golden images: seconds in release, slow under ASan.
ph_add_test(raytrace_statistical_test
  bsdf_test.cpp
  golden_test.cpp
  LIBS ph_raytrace_test_scenes ph_test_golden
  LABELS slow)

if(PH_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(raytrace_benchmark render_benchmark.cpp)
  target_link_libraries(raytrace_benchmark PRIVATE ph_raytrace_test_scenes benchmark::benchmark)
  ph_target_defaults(raytrace_benchmark)
  # Not a Google Benchmark: one measurement of error against a reference at equal time.
  add_executable(raytrace_denoise_benchmark denoise_benchmark.cpp image_compare.cpp)
  target_link_libraries(raytrace_denoise_benchmark PRIVATE ph_raytrace_test_scenes PkgConfig::OIIO)
  ph_target_defaults(raytrace_denoise_benchmark)
endif()
