# Independent checks of the score reader: agreement with MuseScore 3's MIDI export, a sweep of
# the corpus, a libFuzzer target and a benchmark.
add_library(ph_test_agreement STATIC midi_file.cpp agreement.cpp)
target_link_libraries(ph_test_agreement PUBLIC ph_scores ph_core PRIVATE pugixml::pugixml
                                                                         libzip::zip)
ph_target_defaults(ph_test_agreement)

# MuseScore's .mid files are cached in the build tree, keyed by a hash of the score's bytes.
set(PH_MIDI_CACHE_DIR ${CMAKE_BINARY_DIR}/musescore_midi)

ph_add_test(musescore_agreement_test musescore_agreement_test.cpp LIBS ph_test_agreement)
target_compile_definitions(musescore_agreement_test PRIVATE
                           PH_MIDI_CACHE_DIR="${PH_MIDI_CACHE_DIR}")

# The per-file agreement table over the corpus' piano pieces (scripts/musescore_agreement.sh).
add_executable(musescore_agreement_report musescore_agreement_report.cpp)
target_link_libraries(musescore_agreement_report PRIVATE ph_test_agreement)
target_compile_definitions(musescore_agreement_report PRIVATE
                           PH_MIDI_CACHE_DIR="${PH_MIDI_CACHE_DIR}")
ph_target_defaults(musescore_agreement_report)

if(PH_FUZZ)
  # The fuzzer links its own copy of the reader compiled with coverage instrumentation
  # (-fsanitize=fuzzer-no-link), so that libFuzzer sees the reader's branches while the other
  # programs of the build stay uninstrumented.
  get_target_property(ph_scores_sources ph_scores SOURCES)
  get_target_property(ph_scores_dir ph_scores SOURCE_DIR)
  get_target_property(ph_scores_libs ph_scores LINK_LIBRARIES)
  list(TRANSFORM ph_scores_sources PREPEND ${ph_scores_dir}/)
  add_library(ph_scores_fuzz STATIC ${ph_scores_sources})
  target_link_libraries(ph_scores_fuzz PUBLIC ${ph_scores_libs})
  target_compile_options(ph_scores_fuzz PRIVATE -fsanitize=fuzzer-no-link)
  ph_target_defaults(ph_scores_fuzz)

  add_executable(reader_fuzzer reader_fuzzer.cpp)
  target_link_libraries(reader_fuzzer PRIVATE ph_scores_fuzz)
  target_compile_options(reader_fuzzer PRIVATE -fsanitize=fuzzer)
  target_link_options(reader_fuzzer PRIVATE -fsanitize=fuzzer)
  ph_target_defaults(reader_fuzzer)
endif()

if(PH_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(reader_benchmark reader_benchmark.cpp)
  target_link_libraries(reader_benchmark PRIVATE ph_test_util ph_scores benchmark::benchmark)
  ph_target_defaults(reader_benchmark)
endif()
