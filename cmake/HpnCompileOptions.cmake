# Warnings, machine tuning and the sanitizer switch, applied to hpn's own targets through
# the interface target hpn_compile_options (never exported).
include_guard(GLOBAL)
add_library(hpn_compile_options INTERFACE)
target_compile_options(hpn_compile_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wno-missing-field-initializers
  # GCC 12 false positives inside its own AVX-512 intrinsics (inlined from Eigen) and
  # std::string's char_traits (GCC bug 105329: -Wrestrict, and -Wstringop-overflow once
  # <string> comes in through a precompiled header).
  -Wno-maybe-uninitialized -Wno-restrict -Wno-stringop-overflow)
# GCC 12's SLP vectoriser miscompiles ceres::Jet's (value, k) constructor at -O3 (the
# derivative part comes out zero; tests/arm7_world_test.cc catches it). Eigen's own
# kernels use explicit SIMD, so turning the pass off costs hpn little.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(hpn_compile_options INTERFACE -fno-tree-slp-vectorize)
endif()
if(HPN_NATIVE)
  target_compile_options(hpn_compile_options INTERFACE -march=native)
endif()
if(HPN_SANITIZE)
  target_compile_options(hpn_compile_options INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(hpn_compile_options INTERFACE -fsanitize=address,undefined)
endif()
# The fuzz build (HPN_FUZZ, fuzz/): hpn's libraries get libFuzzer's coverage
# instrumentation and ASan + UBSan; the fuzz targets add -fsanitize=fuzzer.
if(HPN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "hpn: HPN_FUZZ needs clang (GCC has no libFuzzer): configure a "
      "separate build folder with -DCMAKE_CXX_COMPILER=clang++-16, or run 'make fuzz'.")
  endif()
  target_compile_options(hpn_compile_options INTERFACE
    -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer -g
    -Wno-unknown-warning-option)  # clang does not know the GCC-only -Wno-* above
  target_link_options(hpn_compile_options INTERFACE -fsanitize=address,undefined)
endif()

# The third-party headers nearly every hpn source includes, precompiled once for
# `target` (HPN_PRECOMPILE_HEADERS), plus any given after it.
function(hpn_precompile_headers target)
  if(HPN_PRECOMPILE_HEADERS)
    target_precompile_headers(${target} PRIVATE <Eigen/Core> <nlohmann/json.hpp> <string> <vector> ${ARGN})
  endif()
endfunction()

# `target` reuses the headers `owner` precompiled (hpn_precompile_headers): for the many
# small executables built with the same flags (notebooks, benchmarks, CLI test suites),
# one precompiled header instead of one each. Each family shares its flags: GCC would
# fall back to the plain headers if they ever differed, clang would refuse to build.
function(hpn_reuse_precompiled_headers target owner)
  if(HPN_PRECOMPILE_HEADERS)
    target_precompile_headers(${target} REUSE_FROM ${owner})
  endif()
endfunction()
