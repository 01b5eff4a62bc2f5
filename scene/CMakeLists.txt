# The scene: hand and arm meshes, skin weights and skinning, the piano, lights and cameras, and
# the per-frame scene building. Each part adds its sources below.
add_library(ph_scene skeleton.cpp)
target_link_libraries(ph_scene PUBLIC ph_solver ph_raytrace ph_scores ph_core Eigen3::Eigen)
ph_target_defaults(ph_scene)
# glTF export (issue 8): tinygltf is header-only; its implementation is compiled in
# gltf_export.cpp alone, as a SYSTEM include, without stb (no images are written).
find_path(PH_TINYGLTF_INCLUDE_DIR tiny_gltf.h REQUIRED)
target_sources(ph_scene PRIVATE gltf_export.cpp gltf_content.cpp)
target_include_directories(ph_scene SYSTEM PRIVATE ${PH_TINYGLTF_INCLUDE_DIR})
target_link_libraries(ph_scene PRIVATE nlohmann_json::nlohmann_json)
# Skin weights and skinning (issue 5).
target_sources(ph_scene PRIVATE skin_weights.cpp skinning.cpp)
# The piano, studio lights, camera presets and their options (issue 5).
target_sources(ph_scene PRIVATE look.cpp skin_relief.cpp key_mesh.cpp piano.cpp studio.cpp camera_rig.cpp)
target_sources(ph_scene PRIVATE body_mesh.cpp body_nails.cpp body_sleeve.cpp sdf_body.cpp polygonize.cpp mesh_decimate.cpp mesh_check.cpp)
# The per-frame scene (issue 5).
target_sources(ph_scene PRIVATE frame_builder.cpp key_contact.cpp played_range.cpp)
