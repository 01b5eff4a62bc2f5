# Config loader tests: the arm-hand model files of config/hand/.
ph_add_test(config_test arm_model_config_test.cpp LIBS ph_config)
# The scene look files of config/scene/.
ph_add_test(config_scene_test scene_config_test.cpp LIBS ph_config)
