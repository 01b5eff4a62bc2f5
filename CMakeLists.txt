# pianohands: a piano score in, a film of two arms and hands playing it out.
cmake_minimum_required(VERSION 3.25)
project(pianohands VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(PH_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PH_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(PH_BENCHMARKS "Build the Google Benchmark programs" ON)

# Same floating-point results whatever the compiler decides about fused multiply-adds.
add_compile_options(-ffp-contract=off)
if(PH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Our own targets get warnings as errors; third-party headers come in as SYSTEM includes
# through their imported targets.
function(ph_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror -Wshadow
                                           -Wno-missing-field-initializers)
  # GCC 12 reports -Wrestrict inside std::string operator+ (GCC bug 105329), a false positive.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
endfunction()

# --- Third-party libraries, all from Debian 12 packages (scripts/setup.sh) ---
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(pugixml REQUIRED)
find_package(libzip REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(embree 3 REQUIRED)
find_package(OpenEXR 3 REQUIRED)
find_package(Threads REQUIRED)
# OpenImageIO and OpenColorIO through pkg-config: their Debian CMake configs point at wrong paths.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
pkg_check_modules(OCIO REQUIRED IMPORTED_TARGET OpenColorIO)

include_directories(${PROJECT_SOURCE_DIR})

# One library a folder, linked along DESIGN.md's one-way arrows:
# core → scores → solver → scene → config → apps, with raytrace beside them feeding scene.
add_subdirectory(core)
add_subdirectory(scores)
add_subdirectory(solver)
add_subdirectory(raytrace)
add_subdirectory(scene)
add_subdirectory(config)
add_subdirectory(apps)

enable_testing()
add_subdirectory(tests)
