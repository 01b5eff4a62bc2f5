add_library(ph_core error.cpp check.cpp progress.cpp atomic_file.cpp sha256.cpp)
target_link_libraries(ph_core PUBLIC Eigen3::Eigen)
ph_target_defaults(ph_core)
