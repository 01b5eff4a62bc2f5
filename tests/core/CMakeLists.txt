ph_add_test(core_test error_test.cpp progress_test.cpp atomic_file_test.cpp)
