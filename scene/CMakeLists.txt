# Filled by later work; an interface target keeps the link graph whole.
add_library(ph_scene INTERFACE)
target_link_libraries(ph_scene INTERFACE ph_solver ph_raytrace ph_scores ph_core)
