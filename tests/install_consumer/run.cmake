# Installs the hpn build tree into WORK_DIR/prefix, builds the consumer against it and
# runs it. Any failing step fails the test.
file(REMOVE_RECURSE "${WORK_DIR}")
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE result)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "failed (${result}): ${ARGN}")
  endif()
endfunction()
run(${CMAKE_COMMAND} --install "${HPN_BINARY_DIR}" --prefix "${WORK_DIR}/prefix")
run(${CMAKE_COMMAND} -S "${CONSUMER_SOURCE_DIR}" -B "${WORK_DIR}/build"
    -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_BUILD_TYPE=${BUILD_TYPE})
run(${CMAKE_COMMAND} --build "${WORK_DIR}/build")
run("${WORK_DIR}/build/consumer")
# The installed tool runs from the prefix too.
run("${WORK_DIR}/prefix/bin/hpn" --version)
# The installed Python package imports from the prefix and reads its own libraries there.
if(PYTHON_EXECUTABLE AND PYTHON_PACKAGE_DIR)
  run(${CMAKE_COMMAND} -E env "PYTHONPATH=${WORK_DIR}/prefix/${PYTHON_PACKAGE_DIR}"
      ${PYTHON_EXECUTABLE} -c "import hpn; assert len(hpn.generate('arm7', seed=0, operators=2, tasks=1, episodes=1, steps=5)) == 10")
endif()

