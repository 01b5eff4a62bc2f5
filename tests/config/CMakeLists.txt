# Config loader tests: the arm-hand model files of config/hand/.
ph_add_test(config_test arm_model_config_test.cpp LIBS ph_config)
# The scene look files of config/scene/.
ph_add_test(config_scene_test scene_config_test.cpp LIBS ph_config)
# The render presets of config/render/presets.toml.
ph_add_test(config_render_presets_test render_presets_test.cpp LIBS ph_config)
