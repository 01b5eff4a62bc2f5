add_library(ph_scores performance.cpp)
target_link_libraries(ph_scores PUBLIC ph_core PRIVATE pugixml::pugixml libzip::zip)
ph_target_defaults(ph_scores)
