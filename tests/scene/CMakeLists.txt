# Tests of the scene: rig, meshes, skinning, piano, frame building.
ph_add_test(scene_skeleton_test skeleton_test.cpp LIBS ph_scene)
include(skin.cmake)
include(mesh.cmake)
include(piano.cmake)
include(gltf.cmake)
include(frame.cmake)
