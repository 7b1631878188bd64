# Warnings, machine tuning and the sanitizer switch, applied to hpn's own targets through
# the interface target hpn_compile_options (never exported).
include_guard(GLOBAL)
add_library(hpn_compile_options INTERFACE)
target_compile_options(hpn_compile_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wno-missing-field-initializers
  # GCC 12 false positives inside its own AVX-512 intrinsics (inlined from Eigen) and
  # std::string's char_traits (GCC bug 105329).
  -Wno-maybe-uninitialized -Wno-restrict)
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
