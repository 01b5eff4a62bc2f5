add_executable(pianohands main.cpp info_command.cpp render_obj_command.cpp)
target_sources(pianohands PRIVATE fingering_command.cpp)
target_sources(pianohands PRIVATE motion_command.cpp metrics_command.cpp motion_json.cpp)
target_sources(pianohands PRIVATE thurstone_command.cpp)
target_link_libraries(pianohands PRIVATE PkgConfig::OIIO)
target_compile_definitions(pianohands PRIVATE PH_VERSION="${PROJECT_VERSION}")
target_link_libraries(pianohands PRIVATE ph_config ph_scene ph_solver ph_raytrace ph_scores
                                         ph_core CLI11::CLI11 nlohmann_json::nlohmann_json)
ph_target_defaults(pianohands)
