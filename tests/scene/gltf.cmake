# Tests of the glTF export: the file read back against the kinematics, then the outside tools
# (Khronos validator under node, a headless Blender import) on a bundled score's export.
ph_add_test(scene_gltf_export_test gltf_export_test.cpp
            LIBS ph_scene ph_solver ph_scores nlohmann_json::nlohmann_json)
foreach(tool validator blender)
  add_test(NAME scene_gltf_${tool}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gltf_tool_test.sh ${tool} $<TARGET_FILE:pianohands>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/gltf_${tool})
  # Exit 77: the tool is absent outside CI (the script fails instead under CI=true).
  set_tests_properties(scene_gltf_${tool} PROPERTIES SKIP_RETURN_CODE 77 LABELS slow)
endforeach()
