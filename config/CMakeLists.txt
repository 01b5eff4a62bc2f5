# TOML configuration files and the loader that maps them onto the modules' Options structs.
add_library(ph_config arm_model_config.cpp)
target_link_libraries(ph_config PUBLIC ph_scene ph_solver ph_raytrace ph_scores ph_core
                                       tomlplusplus::tomlplusplus)
ph_target_defaults(ph_config)
# The look of a frame: config/scene/*.toml → scene::SceneOptions (issue 5).
target_sources(ph_config PRIVATE scene_config.cpp)
