# Finds hpn's dependencies (Debian 12 packages). When one is missing, configuration stops
# with the Debian package that provides it and the script that installs them all.
include_guard(GLOBAL)
find_package(PkgConfig QUIET)

set(HPN_INSTALL_SCRIPT "${CMAKE_CURRENT_LIST_DIR}/../scripts/install_deps.sh")
cmake_path(NORMAL_PATH HPN_INSTALL_SCRIPT)

function(hpn_missing what package)
  message(FATAL_ERROR
    "hpn: ${what} was not found. Install the Debian package '${package}', "
    "or run 'sudo ${HPN_INSTALL_SCRIPT}' to install every dependency.")
endfunction()

if(NOT PkgConfig_FOUND)
  hpn_missing("pkg-config" "pkg-config")
endif()

find_package(Eigen3 3.4 QUIET NO_MODULE)
if(NOT Eigen3_FOUND)
  hpn_missing("Eigen 3.4" "libeigen3-dev")
endif()

find_package(Ceres 2.1 QUIET)
if(NOT Ceres_FOUND)
  hpn_missing("Ceres Solver 2.1" "libceres-dev")
endif()

# Ipopt 3.11 ships only a pkg-config file; its flags carry -DHAVE_CSTDDEF, which the
# headers need.
pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt)
if(NOT IPOPT_FOUND)
  hpn_missing("Ipopt" "coinor-libipopt-dev")
endif()

# CVODES is a superset of CVODE and exports the same symbols: link only cvodes.
find_package(SUNDIALS 6.4 QUIET COMPONENTS cvodes nvecserial sunlinsolspgmr sunnonlinsolfixedpoint)
if(NOT SUNDIALS_FOUND)
  hpn_missing("SUNDIALS 6.4 (CVODES)" "libsundials-dev")
endif()

find_package(Boost 1.74 QUIET COMPONENTS program_options)
if(NOT Boost_FOUND)
  hpn_missing("Boost 1.74 (program_options, math)" "libboost-program-options-dev libboost-math-dev")
endif()

# LEMON's CMake config points at a static non-PIC library; the pkg-config target is the
# shared one (and NetworkSimplex itself is header-only).
pkg_check_modules(LEMON QUIET IMPORTED_TARGET lemon)
if(NOT LEMON_FOUND)
  hpn_missing("LEMON" "liblemon-dev")
endif()

set(HDF5_PREFER_PARALLEL OFF)
find_package(HDF5 QUIET COMPONENTS C CXX)
if(NOT HDF5_FOUND OR HDF5_IS_PARALLEL)
  hpn_missing("HDF5 (serial, C and C++)" "libhdf5-dev")
endif()

find_package(nlohmann_json 3.11 QUIET)
if(NOT nlohmann_json_FOUND)
  hpn_missing("nlohmann-json 3.11" "nlohmann-json3-dev")
endif()

find_package(TBB QUIET)
if(NOT TBB_FOUND)
  hpn_missing("oneTBB" "libtbb-dev")
endif()

# PLplot's CMake config is broken on Debian 12; pkg-config works.
pkg_check_modules(PLPLOTCXX QUIET IMPORTED_TARGET plplot-c++)
if(NOT PLPLOTCXX_FOUND)
  hpn_missing("PLplot (C++)" "libplplot-dev")
endif()

if(HPN_BUILD_TESTS)
  find_package(GTest QUIET)
  if(NOT GTest_FOUND)
    hpn_missing("GoogleTest" "libgtest-dev libgmock-dev")
  endif()
endif()
if(HPN_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(NOT benchmark_FOUND)
    hpn_missing("Google Benchmark" "libbenchmark-dev")
  endif()
endif()
