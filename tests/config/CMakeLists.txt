# Config loader tests: the arm-hand model files of config/hand/.
ph_add_test(config_test arm_model_config_test.cpp LIBS ph_config)
