# The scene: hand and arm meshes, skin weights and skinning, the piano, lights and cameras, and
# the per-frame scene building. Each part adds its sources below.
add_library(ph_scene skeleton.cpp)
target_link_libraries(ph_scene PUBLIC ph_solver ph_raytrace ph_scores ph_core Eigen3::Eigen)
ph_target_defaults(ph_scene)
