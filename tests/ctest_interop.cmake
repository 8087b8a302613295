# Tests of the snapshots against real readers (not Catch2 cases; included by tests/CMakeLists.txt):
#   snapshot_spec_h5py  (label unit)     every dataset and attribute checked against
#                                         docs/snapshot-format.md with h5py (Debian's python3-h5py)
#   interop_readers     (label interop)  yt, swiftsimio and pynbody open a 3-D snapshot and read
#                                         the right values; yt makes a projection. Installs the
#                                         tools once into ${CMAKE_BINARY_DIR}/interop-venv; reported
#                                         SKIPPED (exit 77) when the package index is unreachable.
# Both open files written by write_test_snapshot (tests/write_test_snapshot.cpp).
if(NOT SPH_WITH_IO)
  return()
endif()

add_executable(write_test_snapshot ${CMAKE_CURRENT_LIST_DIR}/write_test_snapshot.cpp)
target_link_libraries(write_test_snapshot PRIVATE sph::io sph_warnings)
sph_use_pch(write_test_snapshot)
target_compile_options(write_test_snapshot PRIVATE ${SPH_TEST_OPT_FLAGS})  # a test fixture: no -O3

# Debian's interpreter, which has python3-h5py (a pyenv or venv python3 earlier on PATH may not).
find_program(SPH_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SPH_SYSTEM_PYTHON)
  find_program(SPH_SYSTEM_PYTHON NAMES python3 REQUIRED)
endif()

add_test(NAME snapshot_spec_h5py
  COMMAND ${SPH_SYSTEM_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/snapshot_spec_check.py
          $<TARGET_FILE:write_test_snapshot> ${CMAKE_CURRENT_BINARY_DIR}/snapshot_spec)
set_tests_properties(snapshot_spec_h5py PROPERTIES LABELS unit TIMEOUT 120)

add_test(NAME interop_readers
  COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/interop/run_interop.sh
          ${CMAKE_BINARY_DIR}/interop-venv $<TARGET_FILE:write_test_snapshot> ${CMAKE_CURRENT_BINARY_DIR}/interop)
set_tests_properties(interop_readers PROPERTIES LABELS interop TIMEOUT 900 SKIP_RETURN_CODE 77)
