# Score reading tests (scores_test) are added with the reader.
