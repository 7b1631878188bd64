# The Python module `hpn` (pybind11): the package python/hpn/ with its compiled part
# hpn._hpn, laid out in build/python/hpn/ so tests import it from the build tree
# (PYTHONPATH=build/python), and installed by `cmake --install` into
# <prefix>/${HPN_PYTHON_INSTALL_DIR} (default lib/python3.X/dist-packages: on Debian's
# sys.path for the /usr/local prefix).
pybind11_add_module(hpn_python NO_EXTRAS  # NO_EXTRAS: no LTO, a faster build
  hpn_module.cc
  bindings/dataset_bindings.cc
  bindings/model_bindings.cc
  bindings/py_support.cc
  bindings/scoring_bindings.cc)
set_target_properties(hpn_python PROPERTIES OUTPUT_NAME _hpn
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/hpn)
target_link_libraries(hpn_python PRIVATE hpn hpn_models hpn_inference hpn_worlds hpn_studies hpn_compile_options)
# hpn.run runs the hpn executable (python/hpn/commands.py): _location.py says where it is,
# the build tree's here and, installed, the one beside the package's prefix.
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/hpn/_location.py
  CONTENT "TOOL = \"$<TARGET_FILE:hpn_tool>\"\n")
add_dependencies(hpn_python hpn_tool)  # the module's hpn.run needs this build's tool
set(HPN_PYTHON_SOURCES hpn/__init__.py hpn/commands.py hpn/models.py hpn/scoring.py)
foreach(source ${HPN_PYTHON_SOURCES})
  configure_file(${source} ${CMAKE_CURRENT_BINARY_DIR}/${source} COPYONLY)
endforeach()

set(HPN_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
  CACHE STRING "Where cmake --install puts the Python package hpn, relative to the prefix")
# Installed, the module finds hpn's libraries relative to itself.
file(RELATIVE_PATH HPN_PYTHON_TO_LIBDIR "/prefix/${HPN_PYTHON_INSTALL_DIR}/hpn" "/prefix/${CMAKE_INSTALL_LIBDIR}")
set_target_properties(hpn_python PROPERTIES INSTALL_RPATH "$ORIGIN/${HPN_PYTHON_TO_LIBDIR}")
install(TARGETS hpn_python LIBRARY DESTINATION ${HPN_PYTHON_INSTALL_DIR}/hpn)
install(FILES ${HPN_PYTHON_SOURCES} DESTINATION ${HPN_PYTHON_INSTALL_DIR}/hpn)
file(RELATIVE_PATH HPN_PYTHON_TO_TOOL "/prefix/${HPN_PYTHON_INSTALL_DIR}/hpn" "/prefix/${CMAKE_INSTALL_BINDIR}/hpn")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/installed_location.py "TOOL = \"${HPN_PYTHON_TO_TOOL}\"\n")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/installed_location.py DESTINATION ${HPN_PYTHON_INSTALL_DIR}/hpn
  RENAME _location.py)

if(HPN_BUILD_TESTS)
  add_test(NAME python_tests
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -rs -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)  # -rs: say why a test skipped
  set_tests_properties(python_tests PROPERTIES LABELS python
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};HPN_TOOL=$<TARGET_FILE:hpn_tool>")
endif()
