# Filled by later work; an interface target keeps the link graph whole.
add_library(ph_raytrace INTERFACE)
target_link_libraries(ph_raytrace INTERFACE ph_core)
