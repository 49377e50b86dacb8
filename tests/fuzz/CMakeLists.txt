# libFuzzer targets (clang only): tests/fuzz/fuzz_<name>.cpp -> fuzz_<name>, each with a checked-in
# seed corpus in tests/fuzz/corpus/<name>/. Configure a separate build with
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DGRAINPACK_BUILD_FUZZERS=ON
# and run one for a bounded time with `cmake --build build-fuzz --target fuzz_run_<name>`
# (FUZZ_SECONDS, default 60). A crash, leak or sanitizer report fails the run. FUZZ_SEED fixes
# libFuzzer's random seed, so that a run (CI's) is reproducible: the same commit explores the same
# inputs, a slower machine a prefix of them. 0, the default, seeds from the clock: exploration.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "GRAINPACK_BUILD_FUZZERS needs clang (libFuzzer); got ${CMAKE_CXX_COMPILER_ID}")
endif()
set(FUZZ_SECONDS 60 CACHE STRING "Seconds each bounded fuzz run lasts")
set(FUZZ_SEED 0 CACHE STRING "libFuzzer -seed of each bounded run (0: from the clock)")
file(GLOB fuzz_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(source IN LISTS fuzz_sources)
  get_filename_component(name ${source} NAME_WE)
  string(REGEX REPLACE "^fuzz_" "" stem ${name})
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE grainpack::grainpack)
  target_compile_options(${name} PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined
                                         -fno-sanitize-recover=all)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${stem})
  set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus_${stem})
  # Fresh work corpus seeded from the checked-in one, so a run never edits the source tree.
  add_custom_target(fuzz_run_${stem}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${work}
    COMMAND ${CMAKE_COMMAND} -E copy_directory ${corpus} ${work}
    # A single input over 10 s counts as a hang, so a hang fails in seconds, not 20 minutes.
    COMMAND $<TARGET_FILE:${name}> -max_total_time=${FUZZ_SECONDS} -seed=${FUZZ_SEED} -print_final_stats=1
            -timeout=10 -rss_limit_mb=2048
            -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/crash_${stem}_ ${work}
    DEPENDS ${name} USES_TERMINAL)
endforeach()
