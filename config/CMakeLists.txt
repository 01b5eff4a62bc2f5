# Filled by later work; an interface target keeps the link graph whole.
add_library(ph_config INTERFACE)
target_link_libraries(ph_config INTERFACE ph_scene ph_solver ph_raytrace ph_scores ph_core)
