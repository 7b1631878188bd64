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

# find_package(name ARGN), or stop naming the Debian package (a macro: the results must
# reach the caller's scope).
macro(hpn_find name what package)
  find_package(${name} ${ARGN} QUIET)
  if(NOT ${name}_FOUND)
    hpn_missing("${what}" "${package}")
  endif()
endmacro()

# pkg_check_modules(prefix IMPORTED_TARGET module), or stop naming the Debian package.
macro(hpn_find_pkgconfig prefix module what package)
  pkg_check_modules(${prefix} QUIET IMPORTED_TARGET ${module})
  if(NOT ${prefix}_FOUND)
    hpn_missing("${what}" "${package}")
  endif()
endmacro()

hpn_find(Eigen3 "Eigen 3.4" "libeigen3-dev" 3.4 NO_MODULE)

hpn_find(Ceres "Ceres Solver 2.1" "libceres-dev" 2.1)

# Ipopt 3.11 ships only a pkg-config file; its flags carry -DHAVE_CSTDDEF, which the
# headers need.
hpn_find_pkgconfig(IPOPT ipopt "Ipopt" "coinor-libipopt-dev")

# CVODES is a superset of CVODE and exports the same symbols: link only cvodes.
hpn_find(SUNDIALS "SUNDIALS 6.4 (CVODES)" "libsundials-dev" 6.4 COMPONENTS cvodes nvecserial sunlinsolspgmr sunnonlinsolfixedpoint)

hpn_find(Boost "Boost 1.74 (program_options, math)" "libboost-program-options-dev libboost-math-dev" 1.74 COMPONENTS program_options)

# LEMON's CMake config points at a static non-PIC library; the pkg-config target is the
# shared one (and NetworkSimplex itself is header-only).
hpn_find_pkgconfig(LEMON lemon "LEMON" "liblemon-dev")

set(HDF5_PREFER_PARALLEL OFF)
find_package(HDF5 QUIET COMPONENTS C CXX)
if(NOT HDF5_FOUND OR HDF5_IS_PARALLEL)
  hpn_missing("HDF5 (serial, C and C++)" "libhdf5-dev")
endif()

hpn_find(nlohmann_json "nlohmann-json 3.11" "nlohmann-json3-dev" 3.11)

hpn_find(TBB "oneTBB" "libtbb-dev")

# MuJoCo's config needs OpenGL and qhull's headers, which libmujoco-dev does not pull in.
hpn_find(OpenGL "OpenGL headers (for MuJoCo's CMake config)" "libgl-dev libopengl-dev")
hpn_find(mujoco "MuJoCo 2.2" "libmujoco-dev libqhull-dev" 2.2)
# Rendered observations: MuJoCo draws through OSMesa, in software (no display, no GPU).
hpn_find_pkgconfig(OSMESA osmesa "OSMesa (offscreen OpenGL)" "libosmesa6-dev")
# PNG figures of rendered frames in the reports.
hpn_find(PNG "libpng" "libpng-dev")

# PLplot's CMake config is broken on Debian 12; pkg-config works.
hpn_find_pkgconfig(PLPLOTCXX plplot-c++ "PLplot (C++)" "libplplot-dev")

if(HPN_BUILD_TESTS)
  hpn_find(GTest "GoogleTest" "libgtest-dev libgmock-dev")
endif()
if(HPN_BUILD_BENCHMARKS)
  hpn_find(benchmark "Google Benchmark" "libbenchmark-dev")
endif()

# hpn-mpi only (HPN_MPI): Boost.MPI, whose config finds Open MPI and Boost.Serialization.
if(HPN_MPI)
  hpn_find(Boost "Boost.MPI 1.74" "libboost-mpi-dev" 1.74 COMPONENTS program_options mpi)
  hpn_find(MPI "Open MPI (mpiexec and the C++ bindings)" "openmpi-bin libopenmpi-dev" COMPONENTS CXX)
endif()
