# The neighbour and kernel tests cross-compiled for aarch64 (NEON) and run under qemu-user
# (scripts/check_aarch64.sh). Label `cross`, which the presets' test runs exclude (it takes
# several CPU-minutes under emulation): run it with  ctest --test-dir build/ci -L cross.
# Reported SKIPPED (exit 77) without g++-aarch64-linux-gnu and qemu-user.
find_program(SPH_BASH bash)
if(NOT SPH_BASH)
  return()
endif()
add_test(NAME "cross: neighbour and kernel tests on aarch64 NEON under qemu"
  COMMAND ${SPH_BASH} ${CMAKE_CURRENT_LIST_DIR}/../scripts/check_aarch64.sh ${CMAKE_BINARY_DIR}/aarch64)
set_tests_properties("cross: neighbour and kernel tests on aarch64 NEON under qemu" PROPERTIES
  LABELS cross SKIP_RETURN_CODE 77 TIMEOUT 3600)
