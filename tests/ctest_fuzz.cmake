# The fuzz harnesses (tests/fuzz): in this build, their replay of the seed corpus and of every
# input that once failed; the fuzzing itself is the preset fuzz (clang + libFuzzer).
add_subdirectory(${CMAKE_CURRENT_LIST_DIR}/fuzz ${CMAKE_CURRENT_BINARY_DIR}/fuzz)
