# The pianohands program: one source a subcommand, registered in main.cpp.
add_executable(pianohands
  main.cpp
  score_flags.cpp
  info_command.cpp
  fingering_command.cpp
  motion_command.cpp
  motion_json.cpp
  metrics_command.cpp
  thurstone_command.cpp
  render_obj_command.cpp)
target_compile_definitions(pianohands PRIVATE PH_VERSION="${PROJECT_VERSION}")
# OpenImageIO directly for the PNG chart of `pianohands thurstone`.
target_link_libraries(pianohands PRIVATE ph_config ph_scene ph_solver ph_raytrace ph_scores
                                         ph_core CLI11::CLI11 nlohmann_json::nlohmann_json
                                         PkgConfig::OIIO)
ph_target_defaults(pianohands)
