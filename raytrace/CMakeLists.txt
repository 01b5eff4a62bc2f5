# The path tracer: Embree BVHs, BSDFs, lights, integrator, film and image output.
add_library(ph_raytrace
  bsdf.cpp
  bsdf_dielectric.cpp
  bsdf_lobes.cpp
  bump.cpp
  camera.cpp
  denoise_atrous.cpp
  denoise_regression.cpp
  denoiser.cpp
  display.cpp
  distribution.cpp
  embree_device.cpp
  environment.cpp
  film.cpp
  image_io.cpp
  integrator.cpp
  light.cpp
  material.cpp
  microfacet.cpp
  obj_loader.cpp
  render.cpp
  sampler.cpp
  scene.cpp
  subsurface.cpp
  texture.cpp
  vec.cpp
)
target_link_libraries(ph_raytrace PUBLIC ph_core
                      PRIVATE embree PkgConfig::OIIO OpenEXR::OpenEXR PkgConfig::OCIO
                              Threads::Threads)
ph_target_defaults(ph_raytrace)
# sqrt and friends need not set errno: without this every std::sqrt is the instruction plus a
# compare and a branch to the libm call for negative arguments. Results are the same bits.
target_compile_options(ph_raytrace PRIVATE -fno-math-errno)
