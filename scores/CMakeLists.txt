add_library(ph_scores performance.cpp text_encoding.cpp mxl_archive.cpp part_reader.cpp
                      repeat_unfolder.cpp performance_builder.cpp reader.cpp
                      xml_values.cpp midi_writer.cpp)
target_link_libraries(ph_scores PUBLIC ph_core PRIVATE pugixml::pugixml libzip::zip)
ph_target_defaults(ph_scores)
