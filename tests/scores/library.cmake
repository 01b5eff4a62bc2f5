# The bundled scores of scores/library/ and their fingering.
ph_add_test(scores_library_test library_test.cpp LIBS ph_scores)
