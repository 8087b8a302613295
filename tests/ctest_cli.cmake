# Bad command-line input to the example programs exits with status 2 and one line naming the
# flag (tests/cli_expect.sh checks status, line count and message).
function(sph_cli_error prog name pattern)
  if(TARGET ${prog})
    add_test(NAME "cli: ${prog} ${name}"
      COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_expect.sh 2 "${pattern}" $<TARGET_FILE:${prog}> ${ARGN})
    set_tests_properties("cli: ${prog} ${name}" PROPERTIES LABELS unit)
  endif()
endfunction()

sph_cli_error(shock_tube_grid "unknown scheme" "--scheme" --scheme upwind)
sph_cli_error(shock_tube_grid "non-positive cells" "--cells" --cells -5)
sph_cli_error(shock_tube_grid "malformed state" "--left" --left 1,0)
sph_cli_error(shock_tube_grid "t-end <= 0" "--t-end" --t-end 0)

sph_cli_error(sod_shock_tube "unknown kernel" "--kernel" --kernel quintic)
sph_cli_error(sod_shock_tube "negative particle count" "--particles" --particles -10)
sph_cli_error(sod_shock_tube "malformed state" "--right" --right 0.125,0,abc)
sph_cli_error(sod_shock_tube "non-physical state" "--left" --left -1,0,1)
sph_cli_error(sod_shock_tube "t-end <= 0" "--t-end" --t-end -1)
sph_cli_error(sod_shock_tube "unwritable output directory" "--out" --out /proc/sph-cannot-write-here)
sph_cli_error(sod_shock_tube "unknown viscosity" "--viscosity" --viscosity strong)
sph_cli_error(sod_shock_tube "xsph out of range" "--xsph" --xsph 1.5)
sph_cli_error(sod_shock_tube "target-l1 <= 0" "--target-l1" --target-l1 0)
sph_cli_error(sod_shock_tube "target-l1 with particles" "--target-l1" --target-l1 1e-3 --particles 900)
sph_cli_error(sod_shock_tube "target-l1 outside the table" "--target-l1" --target-l1 1e-3 --dim 3)
sph_cli_error(sod_shock_tube "target-l1 of an uncharted method" "--target-l1" --target-l1 1e-3 --viscosity off)
sph_cli_error(sod_shock_tube "target-l1 out of reach" "--target-l1" --target-l1 1e-7)
