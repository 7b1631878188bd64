# GoogleTest suite under ctest. Labels: every test is `unit` unless it says otherwise;
# `cli` runs the hpn tool, `install` installs hpn and builds a consumer project against
# it. The default run (make test) runs them all; longer checks get the label `long`,
# which the default run skips.
include(GoogleTest)

function(hpn_test_executable target)
  cmake_parse_arguments(ARG "" "TEST_FILTER" "LABELS;LIBS;SOURCES" ${ARGN})
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE hpn::hpn GTest::gtest GTest::gtest_main
    hpn_compile_options ${ARG_LIBS})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE
    HPN_TOOL_PATH="$<TARGET_FILE:hpn_tool>"
    HPN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(NOT ARG_TEST_FILTER)
    set(ARG_TEST_FILTER "*")
  endif()
  gtest_discover_tests(${target} PROPERTIES LABELS "${ARG_LABELS}"
    DISCOVERY_TIMEOUT 60 TEST_FILTER "${ARG_TEST_FILTER}")
endfunction()

# One suite, tests/<unit>_test.cc, as the executable <unit>_test.
function(hpn_test unit)
  hpn_test_executable(${unit}_test SOURCES ${unit}_test.cc ${ARGN})
endfunction()

# The unit suites, as one executable: GoogleTest's, Eigen's and nlohmann/json's headers
# precompiled once and one link for all of them (the build is most of `make test`'s
# time). Each suite stays its own file; ctest still runs every test on its own. Some
# suites use a dependency's headers directly (Ceres, oneTBB, Boost, HDF5).
set(HPN_UNIT_SUITES
    adaptation atomic_file candidates episode_stream job_ranks csv_dataset_io cvode_integrator dataset
    flow_adaptation flow_matching folded_network habit_densities habit_model json_fields linear_assignment state_density model_io
    operator_assignment optimal_transport outcomes physics_flow posterior posterior_metrics predictive_spread progress readouts
    report rng split statistics studies threads trainer user_model
    arm7_world stack_world noise_model hdf5_dataset_io hdf5_read_guard observations conv2d pixel_network pixel_model
    factors past_solvers mlp reverse_scorer trial_metrics velocity_field)
list(TRANSFORM HPN_UNIT_SUITES APPEND _test.cc OUTPUT_VARIABLE HPN_UNIT_SOURCES)
# The suites whose fixture renders and trains a model once for all their tests run as
# one ctest each: as one test per process, every test would pay for the fixture again.
set(HPN_WHOLE_SUITES PixelModelTest)
list(JOIN HPN_WHOLE_SUITES ".*:" HPN_WHOLE_SUITES_FILTER)
set(HPN_WHOLE_SUITES_FILTER "${HPN_WHOLE_SUITES_FILTER}.*")
hpn_test_executable(unit_tests SOURCES ${HPN_UNIT_SOURCES}
  LIBS Ceres::ceres TBB::tbb Boost::headers HDF5::HDF5 TEST_FILTER "-${HPN_WHOLE_SUITES_FILTER}")
hpn_precompile_headers(unit_tests <gtest/gtest.h>)
foreach(suite ${HPN_WHOLE_SUITES})
  add_test(NAME ${suite} COMMAND unit_tests --gtest_filter=${suite}.*)
  # A renamed suite would select nothing, which gtest counts as a pass.
  set_tests_properties(${suite} PROPERTIES LABELS unit FAIL_REGULAR_EXPRESSION "\\[  PASSED  \\] 0 tests")
endforeach()
# The full default corpus, trained: slow, so `make long` only.
hpn_test(arm7_scoring LABELS long)
# Suites that run the hpn tool (one precompiled header for all of them).
foreach(unit cli cli_errors cli_faults cli_outputs flow_cli readouts_cli streaming_cli)
  hpn_test(${unit} LABELS cli)
  add_dependencies(${unit}_test hpn_tool)
  if(unit STREQUAL "cli")
    hpn_precompile_headers(cli_test <gtest/gtest.h>)
  else()
    hpn_reuse_precompiled_headers(${unit}_test cli_test)
  endif()
endforeach()
hpn_reuse_precompiled_headers(arm7_scoring_test cli_test)
# A fourth world registered by the test itself, run through the tool in process.
hpn_test_executable(plugin_world_test SOURCES plugin_world_test.cc LIBS hpn_cli LABELS cli)
hpn_reuse_precompiled_headers(plugin_world_test cli_test)

# cmake --install into a scratch prefix, then configure, build and run a consumer
# project that does find_package(hpn) and links hpn::hpn.
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND}
    -DHPN_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install_consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_consumer_work
    -DBUILD_TYPE=$<CONFIG>
    "-DPYTHON_EXECUTABLE=$<$<TARGET_EXISTS:hpn_python>:${Python3_EXECUTABLE}>"
    "-DPYTHON_PACKAGE_DIR=$<$<TARGET_EXISTS:hpn_python>:${HPN_PYTHON_INSTALL_DIR}>"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer/run.cmake)
set_tests_properties(install_consumer PROPERTIES LABELS install TIMEOUT 300)

# The HDF5 layout is readable with h5py alone (scripts/install_deps.sh installs Debian's
# python3-h5py, which only Debian's own interpreter sees).
find_program(HPN_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME h5py_reads_dataset
  COMMAND ${CMAKE_COMMAND} -E env HPN_TOOL=$<TARGET_FILE:hpn_tool>
    ${HPN_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/h5py_reads_dataset.py)
set_tests_properties(h5py_reads_dataset PROPERTIES LABELS cli)
# The targets' layers: each folder includes only the layers below it, inference's headers no model.
add_test(NAME layering COMMAND ${HPN_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/layering.py ${PROJECT_SOURCE_DIR})
set_tests_properties(layering PROPERTIES LABELS unit)
# Every report kind the tool writes matches its JSON Schema in docs/schemas/ (Debian's
# python3-jsonschema); the notebooks test checks the notebooks' reports the same way.
add_test(NAME report_schemas
  COMMAND ${HPN_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/validate_reports.py
    ${PROJECT_SOURCE_DIR}/docs/schemas --run $<TARGET_FILE:hpn_tool>)
set_tests_properties(report_schemas PROPERTIES LABELS cli TIMEOUT 300)
if(HPN_NOTEBOOKS)
  hpn_test(notebooks LABELS notebook)
  target_compile_definitions(notebooks_test PRIVATE HPN_NOTEBOOK_DIR="${PROJECT_BINARY_DIR}/notebooks_cpp"
    HPN_DEBIAN_PYTHON="${HPN_DEBIAN_PYTHON}")
  add_dependencies(notebooks_test ${HPN_NOTEBOOKS})
  hpn_reuse_precompiled_headers(notebooks_test cli_test)
endif()

# hpn-mpi under mpiexec (a test program that never initialises MPI itself).
if(HPN_MPI)
  hpn_test(mpi_cli LABELS mpi)
  add_dependencies(mpi_cli_test hpn_tool hpn_mpi_tool)
  target_compile_definitions(mpi_cli_test PRIVATE HPN_MPI_TOOL_PATH="$<TARGET_FILE:hpn_mpi_tool>"
    HPN_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  hpn_reuse_precompiled_headers(mpi_cli_test cli_test)
endif()
