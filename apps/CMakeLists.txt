# The render job's frame lists, output patterns and resumable frame loop, apart from the
# program so that tests/apps can drive them.
add_library(ph_render_job STATIC frame_spec.cpp render_job.cpp)
target_link_libraries(ph_render_job PUBLIC ph_config ph_raytrace ph_core PRIVATE PkgConfig::OIIO)
ph_target_defaults(ph_render_job)

# The comparison study's pairs, response sheet and metrics table (`pianohands compare`).
add_library(ph_compare_study STATIC compare_study.cpp)
target_link_libraries(ph_compare_study PUBLIC ph_solver ph_core)
ph_target_defaults(ph_compare_study)

# The pianohands program: one source a subcommand, registered in main.cpp.
add_executable(pianohands
  main.cpp
  midi_command.cpp
  render_command.cpp
  score_flags.cpp
  info_command.cpp
  fingering_command.cpp
  motion_command.cpp
  motion_json.cpp
  motion_frames.cpp
  metrics_command.cpp
  thurstone_command.cpp
  render_obj_command.cpp
  export_command.cpp
  compare_command.cpp)
target_compile_definitions(pianohands PRIVATE PH_VERSION="${PROJECT_VERSION}")
# OpenImageIO directly for the PNG chart of `pianohands thurstone`.
target_link_libraries(pianohands PRIVATE ph_compare_study ph_render_job ph_config ph_scene
                                         ph_solver ph_raytrace ph_scores
                                         ph_core CLI11::CLI11 nlohmann_json::nlohmann_json
                                         PkgConfig::OIIO)
ph_target_defaults(pianohands)
