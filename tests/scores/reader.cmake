# The MusicXML reader's tests (scores/reader.h).
ph_add_test(scores_reader_test reader_timing_test.cpp reader_notes_test.cpp
            reader_repeats_test.cpp reader_input_test.cpp reader_tempo_test.cpp
            LIBS ph_scores libzip::zip)
ph_add_test(scores_reader_corpus_test reader_corpus_test.cpp LIBS ph_scores)
