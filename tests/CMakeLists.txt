# GoogleTest suite under ctest. Labels: every test is `unit` unless it says otherwise;
# `cli` runs the hpn tool, `install` installs hpn and builds a consumer project against
# it. The default run (make test) runs them all; longer checks get the label `long`,
# which the default run skips.
include(GoogleTest)

function(hpn_test unit)
  cmake_parse_arguments(ARG "" "" "LABELS;LIBS" ${ARGN})
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  add_executable(${unit}_test ${unit}_test.cc)
  target_link_libraries(${unit}_test PRIVATE hpn::hpn GTest::gtest GTest::gtest_main
    hpn_compile_options ${ARG_LIBS})
  target_include_directories(${unit}_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${unit}_test PRIVATE
    HPN_TOOL_PATH="$<TARGET_FILE:hpn_tool>"
    HPN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${unit}_test PROPERTIES LABELS "${ARG_LABELS}"
    DISCOVERY_TIMEOUT 60)
endfunction()

# Unit suites that link only hpn and GoogleTest.
foreach(unit
    adaptation atomic_file candidates csv_dataset_io cvode_integrator dataset
    flow_adaptation flow_matching folded_network habit_model linear_assignment model_io
    operator_assignment optimal_transport physics_flow posterior predictive_spread progress readouts
    report rng split statistics studies trainer user_model)
  hpn_test(${unit})
endforeach()
# Suites that use a dependency's headers directly.
hpn_test(arm7_world LIBS Ceres::ceres)
hpn_test(stack_world LIBS TBB::tbb)
hpn_test(noise_model LIBS Boost::headers)
hpn_test(hdf5_dataset_io LIBS HDF5::HDF5)
hpn_test(observations LIBS HDF5::HDF5)
hpn_test(conv2d LIBS TBB::tbb)
hpn_test(pixel_network)
hpn_test(pixel_model)
hpn_test(factors LIBS Ceres::ceres)
hpn_test(past_solvers LIBS Boost::headers)
hpn_test(mlp LIBS Ceres::ceres)
hpn_test(reverse_scorer LIBS TBB::tbb)
hpn_test(velocity_field LIBS Ceres::ceres)
# The full default corpus, trained: slow, so `make long` only.
hpn_test(arm7_scoring LABELS long)
# Suites that run the hpn tool.
foreach(unit cli cli_errors cli_outputs flow_cli readouts_cli)
  hpn_test(${unit} LABELS cli)
  add_dependencies(${unit}_test hpn_tool)
endforeach()

# cmake --install into a scratch prefix, then configure, build and run a consumer
# project that does find_package(hpn) and links hpn::hpn.
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND}
    -DHPN_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install_consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_consumer_work
    -DBUILD_TYPE=$<CONFIG>
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer/run.cmake)
set_tests_properties(install_consumer PROPERTIES LABELS install TIMEOUT 300)

# The HDF5 layout is readable with h5py alone (scripts/install_deps.sh installs Debian's
# python3-h5py, which only Debian's own interpreter sees).
find_program(HPN_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME h5py_reads_dataset
  COMMAND ${CMAKE_COMMAND} -E env HPN_TOOL=$<TARGET_FILE:hpn_tool>
    ${HPN_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/h5py_reads_dataset.py)
set_tests_properties(h5py_reads_dataset PROPERTIES LABELS cli)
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
endif()
