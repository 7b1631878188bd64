# fuzz/: libFuzzer targets for hpn's file readers, and their replay in the default tests.
#
# HPN_FUZZ=ON (clang 16, a build folder of its own; `make fuzz`): each <target> is a
# libFuzzer binary with ASan + UBSan. `ctest -L fuzz` runs each over fuzz/corpus/<target>/
# for HPN_FUZZ_SECONDS (new inputs go to <build>/fuzz/corpus/<target>/, never into the
# committed seeds), in fork mode so that one finding does not end the run: every input
# that crashes, leaks, runs out of memory or takes over 10 s is written to
# fuzz/regressions/<target>/, and `make fuzz` fails when a new one appears there.
#
# Otherwise (any build with HPN_BUILD_TESTS, g++ included): <target>_replay runs the same
# LLVMFuzzerTestOneInput over the seed corpus, fuzz/regressions/<target>/ and
# fuzz/known_library_crashes/<target>/ (inputs that crash libhdf5 itself, which hpn's
# read guard turns into errors) without libFuzzer (replay_main.cc), as ctest tests
# labelled fuzz_replay, so every past finding stays fixed.
set(HPN_FUZZ_SECONDS 20 CACHE STRING "Seconds that ctest -L fuzz runs each fuzzer")

set(HPN_FUZZ_TARGETS)
function(hpn_fuzz_target name)
  if(HPN_FUZZ)
    set(target ${name})
    add_executable(${target} ${name}.cc ${ARGN})
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
    file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name}
                        ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    add_test(NAME fuzz_${name}
      COMMAND ${target} -max_total_time=${HPN_FUZZ_SECONDS} -print_final_stats=1
        -fork=1 -ignore_crashes=1 -ignore_ooms=1 -ignore_timeouts=1 -timeout=10
        -artifact_prefix=${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name}/
        ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    math(EXPR timeout "${HPN_FUZZ_SECONDS} + 300")
    set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT ${timeout})
  else()
    set(target ${name}_replay)
    add_executable(${target} ${name}.cc replay_main.cc ${ARGN})
    add_test(NAME ${target}
      COMMAND ${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
        ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name}
        ${CMAKE_CURRENT_SOURCE_DIR}/known_library_crashes/${name})
    set_tests_properties(${target} PROPERTIES LABELS fuzz_replay TIMEOUT 60)
  endif()
  target_link_libraries(${target} PRIVATE hpn hpn_models hpn_compile_options)
  # test_util.h for BitIdentical.
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  set(HPN_FUZZ_TARGETS ${HPN_FUZZ_TARGETS} ${target} PARENT_SCOPE)
endfunction()

hpn_fuzz_target(hdf5_dataset_fuzzer)
hpn_fuzz_target(csv_dataset_fuzzer)
hpn_fuzz_target(model_file_fuzzer)
hpn_fuzz_target(points_csv_fuzzer)

# `cmake --build <dir> --target hpn_fuzzers` builds these and what they need only.
add_custom_target(hpn_fuzzers DEPENDS ${HPN_FUZZ_TARGETS})
