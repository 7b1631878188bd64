cmake_minimum_required(VERSION 3.25)
project(hpn VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Reverse scoring in habit / physics / nuisance robot world models")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HPN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HPN_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(HPN_BUILD_NOTEBOOKS "Build the notebook programs in notebooks_cpp/" ON)
option(HPN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HPN_NATIVE "Tune for this machine (-march=native)" ON)
# libFuzzer targets in fuzz/ (clang only, in a build folder of its own: `make fuzz`).
option(HPN_FUZZ "Build the libFuzzer targets in fuzz/ with clang, ASan and UBSan" OFF)
option(BUILD_SHARED_LIBS "Build hpn's libraries as shared libraries" ON)
# Eigen, nlohmann/json and GoogleTest parsed once per target instead of once per file:
# most of a clean build's time was their headers.
option(HPN_PRECOMPILE_HEADERS "Precompile the heaviest third-party headers per target" ON)
# hpn-mpi, the tool on MPI ranks: its own executable, so that hpn, the library and the
# default tests never initialise MPI (the tests labelled `mpi` run hpn-mpi under mpiexec).
option(HPN_MPI "Build hpn-mpi, the hpn tool on MPI ranks (Boost.MPI over Open MPI)" ON)
option(HPN_BUILD_PYTHON "Build the Python module hpn (python/) where pybind11 and Python's headers are found" ON)

include(GNUInstallDirs)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
configure_file(cmake/version.h.in "${PROJECT_BINARY_DIR}/include/hpn/version.h" @ONLY)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(HpnDependencies)
include(HpnCompileOptions)

add_subdirectory(src)
add_subdirectory(ode)
add_subdirectory(densities)
add_subdirectory(models)
add_subdirectory(inference)
add_subdirectory(worlds)
add_subdirectory(studies)
add_subdirectory(tool)
if(HPN_MPI)
  add_subdirectory(tool/mpi)
endif()

# The umbrella target: link hpn::hpn to get every library.
add_library(hpn_all INTERFACE)
target_link_libraries(hpn_all INTERFACE hpn hpn_ode hpn_densities hpn_models hpn_inference hpn_worlds hpn_studies)
set_target_properties(hpn_all PROPERTIES EXPORT_NAME hpn)
set_target_properties(hpn PROPERTIES EXPORT_NAME core)
set_target_properties(hpn_ode PROPERTIES EXPORT_NAME ode)
set_target_properties(hpn_densities PROPERTIES EXPORT_NAME densities)
set_target_properties(hpn_models PROPERTIES EXPORT_NAME models)
set_target_properties(hpn_inference PROPERTIES EXPORT_NAME inference)
set_target_properties(hpn_worlds PROPERTIES EXPORT_NAME worlds)
set_target_properties(hpn_studies PROPERTIES EXPORT_NAME studies)
add_library(hpn::hpn ALIAS hpn_all)

if(HPN_BUILD_TESTS)
  enable_testing()
endif()
# Notebooks before tests: the tests run their --quick modes.
if(HPN_BUILD_NOTEBOOKS AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/notebooks_cpp/CMakeLists.txt")
  add_subdirectory(notebooks_cpp)
endif()
# The Python module: with shared libraries (a module links them) and without the
# sanitizers (an instrumented module needs its runtime preloaded into the interpreter).
if(HPN_BUILD_PYTHON AND BUILD_SHARED_LIBS AND NOT HPN_SANITIZE)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)  # Debian's: it sees python3-numpy and pytest
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG QUIET)
  if(Python3_FOUND AND pybind11_FOUND)
    add_subdirectory(python)
  else()
    message(STATUS "hpn: no Python module (needs pybind11-dev and python3-dev: scripts/install_deps.sh)")
  endif()
endif()
if(HPN_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(HPN_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
# The fuzzers (HPN_FUZZ), or their replay over the seed corpus and past findings (tests).
if(HPN_FUZZ)
  enable_testing()
endif()
if(HPN_FUZZ OR HPN_BUILD_TESTS)
  add_subdirectory(fuzz)
endif()

include(HpnInstall)
