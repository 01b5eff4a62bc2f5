# The piano, studio and camera presets (issue 5): tests, and the still tool (not a test).
ph_add_test(scene_piano_test piano_test.cpp piano_studio_test.cpp camera_rig_test.cpp look_test.cpp
            LIBS ph_scene ph_config)
add_executable(piano_still piano_still.cpp)
target_link_libraries(piano_still PRIVATE ph_config ph_scene)
ph_target_defaults(piano_still)
