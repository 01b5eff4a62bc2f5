# The MIDI writer, read back by the tests' own reader (midi_file.cpp of ph_test_agreement).
ph_add_test(midi_writer_test midi_writer_test.cpp LIBS ph_test_agreement ph_scores)
