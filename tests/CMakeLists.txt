# GoogleTest suites mirroring the source folders, plus the benchmarks and fuzzers.
find_package(GTest REQUIRED)
include(GoogleTest)

add_library(ph_test_util STATIC test_util.cpp)
target_link_libraries(ph_test_util PUBLIC GTest::gtest ph_core)
target_compile_definitions(ph_test_util PUBLIC PH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ph_target_defaults(ph_test_util)

# ph_add_test(NAME src... LIBS lib...): one test program, each of its tests a ctest test.
function(ph_add_test name)
  cmake_parse_arguments(ARG "" "" "LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ph_test_util GTest::gtest_main ${ARG_LIBS})
  ph_target_defaults(${name})
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       PROPERTIES LABELS "${ARG_LABELS}")
endfunction()

# Golden-image comparison for the suites that render (raytrace, scene).
add_library(ph_test_golden STATIC golden_image.cpp)
target_link_libraries(ph_test_golden PUBLIC ph_test_util ph_raytrace)
ph_target_defaults(ph_test_golden)

ph_add_test(layering_test layering_test.cpp)
add_subdirectory(core)
add_subdirectory(scores)
foreach(folder solver raytrace scene config apps scripts)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/CMakeLists.txt)
    add_subdirectory(${folder})
  endif()
endforeach()
