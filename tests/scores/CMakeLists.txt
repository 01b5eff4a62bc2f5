# Score-reading tests, one CMake file per concern so they can grow independently.
include(${CMAKE_CURRENT_LIST_DIR}/reader.cmake OPTIONAL)
include(${CMAKE_CURRENT_LIST_DIR}/library.cmake OPTIONAL)
include(${CMAKE_CURRENT_LIST_DIR}/agreement.cmake OPTIONAL)
include(${CMAKE_CURRENT_LIST_DIR}/midi_writer.cmake OPTIONAL)
