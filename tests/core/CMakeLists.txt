ph_add_test(core_test error_test.cpp progress_test.cpp atomic_file_test.cpp)
ph_add_test(core_sha256_test sha256_test.cpp)
