# Filled by later work; an interface target keeps the link graph whole.
add_library(ph_solver INTERFACE)
target_link_libraries(ph_solver INTERFACE ph_scores ph_core)
