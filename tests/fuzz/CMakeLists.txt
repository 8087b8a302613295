# The fuzz harnesses (tests/fuzz/fuzz_*.cpp, docs/fuzzing.md), built two ways:
# - with libFuzzer (preset fuzz: clang, ASan + UBSan, SPH_BUILD_FUZZERS=ON): the programs
#   fuzz_<name>, and the ctest cases "fuzz: <name>" that fuzz each for SPH_FUZZ_SECONDS from its
#   seed corpus (tests/fuzz/corpus/<name>) and "fuzz: <name> regressions" that replay the inputs
#   that once failed (tests/fuzz/regressions/<name>);
# - without it (any other build with the tests, GCC): fuzz_<name>_replay, a main that runs the
#   harness once on each seed and regression input, as the ctest case "fuzz replay: <name>" of
#   the default suite.
set(_fuzz_dir ${CMAKE_CURRENT_SOURCE_DIR})
# Leaks are failures; a short allocation history and a small quarantine keep HDF5's many
# allocations cheap under ASan (the snapshot harness runs at tens of inputs a second).
set(_fuzz_env "ASAN_OPTIONS=detect_leaks=1:malloc_context_size=8:quarantine_size_mb=16;UBSAN_OPTIONS=print_stacktrace=1")
set(SPH_FUZZ_SECONDS 60 CACHE STRING "Seconds each harness fuzzes in its ctest case (preset fuzz)")
# A fixed seed, so that the mutations CI tries are (up to the machine's speed) the same each run
# and a failure there repeats; 0 draws one from the clock.
set(SPH_FUZZ_SEED 18 CACHE STRING "libFuzzer -seed of the ctest cases (0: random)")

# sph_fuzz_harness(name LIBS lib... [ARGS libFuzzer-flag...])
function(sph_fuzz_harness name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "LIBS;ARGS")
  set(src ${_fuzz_dir}/fuzz_${name}.cpp)
  if(SPH_BUILD_FUZZERS)
    set(target fuzz_${name})
    add_executable(${target} ${src})
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    set(target fuzz_${name}_replay)
    add_executable(${target} ${src} ${_fuzz_dir}/replay_main.cpp)
    target_compile_options(${target} PRIVATE ${SPH_TEST_OPT_FLAGS})  # -O1, as the tests
  endif()
  target_include_directories(${target} PRIVATE ${_fuzz_dir} ${PROJECT_SOURCE_DIR}/src/apps)
  target_link_libraries(${target} PRIVATE sph_warnings ${arg_LIBS})
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  set(corpus ${_fuzz_dir}/corpus/${name})
  file(GLOB regressions CONFIGURE_DEPENDS ${_fuzz_dir}/regressions/${name}/*)
  if(SPH_BUILD_FUZZERS)
    set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
    set(artifacts ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
    file(MAKE_DIRECTORY ${work} ${artifacts})
    set(dict)
    if(EXISTS ${_fuzz_dir}/${name}.dict)
      set(dict -dict=${_fuzz_dir}/${name}.dict)
    endif()
    # New inputs go to the first directory (the build's), never into the source tree; a failing
    # input lands in <build>/tests/fuzz/artifacts (docs/fuzzing.md: keep it as a regression).
    add_test(NAME "fuzz: ${name}"
      COMMAND ${target} -max_total_time=${SPH_FUZZ_SECONDS} -seed=${SPH_FUZZ_SEED} -timeout=10 -rss_limit_mb=2048
              -print_final_stats=1
              -artifact_prefix=${artifacts}/${name}- ${dict} ${arg_ARGS} ${work} ${corpus})
    set_tests_properties("fuzz: ${name}" PROPERTIES LABELS "fuzz" TIMEOUT 600 ENVIRONMENT "${_fuzz_env}")
    if(regressions)
      add_test(NAME "fuzz: ${name} regressions" COMMAND ${target} -close_fd_mask=1 ${regressions})
      set_tests_properties("fuzz: ${name} regressions" PROPERTIES LABELS "fuzz" ENVIRONMENT "${_fuzz_env}")
    endif()
  else()
    add_test(NAME "fuzz replay: ${name}" COMMAND ${target} ${corpus} ${regressions})
    set_tests_properties("fuzz replay: ${name}" PROPERTIES LABELS "unit" PASS_REGULAR_EXPRESSION "replay: [1-9][0-9]* input")
  endif()
endfunction()

# Output: the command-line harness prints a help or an error line per input (closed: 3 = stdout
# and stderr; libFuzzer's own report still shows); the others print only what breaks (1 = stdout).
sph_fuzz_harness(snapshot LIBS sph::io sph_params ARGS -close_fd_mask=1 -max_len=512 -len_control=0)
sph_fuzz_harness(params LIBS sph_params ARGS -close_fd_mask=1 -max_len=4096)
sph_fuzz_harness(command_line LIBS sph_command_line sph::io sph_params ARGS -close_fd_mask=3 -max_len=1024)
