# Tests of the scene: rig, meshes, skinning, piano, frame building.
ph_add_test(scene_skeleton_test skeleton_test.cpp LIBS ph_scene)
# The skin's bump-mapped relief (height field, gradient, TOML keys).
ph_add_test(scene_skin_relief_test skin_relief_test.cpp LIBS ph_scene ph_config)
include(skin.cmake)
include(mesh.cmake)
include(piano.cmake)
include(gltf.cmake)
include(frame.cmake)
