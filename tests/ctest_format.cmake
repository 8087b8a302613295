# The tracked C++ files follow .clang-format (scripts/check_format.sh; included by
# tests/CMakeLists.txt). Reported SKIPPED (exit 77) when clang-format is not installed.
find_program(SPH_BASH bash)
if(NOT SPH_BASH)
  return()
endif()
add_test(NAME "format: tracked C++ files follow .clang-format"
  COMMAND ${SPH_BASH} ${CMAKE_CURRENT_LIST_DIR}/../scripts/check_format.sh)
set_tests_properties("format: tracked C++ files follow .clang-format" PROPERTIES
  LABELS unit SKIP_RETURN_CODE 77 TIMEOUT 300)
