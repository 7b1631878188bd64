# cmake --install: headers, libraries, the hpn tool and a CMake package, so that
#   find_package(hpn) + target_link_libraries(app hpn::hpn)
# works in another project (tests/install_consumer builds such a project).
include(CMakePackageConfigHelpers)

install(TARGETS hpn hpn_ode hpn_densities hpn_models hpn_inference hpn_worlds hpn_studies hpn_all hpn_tool
  EXPORT hpnTargets
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/hpn DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES "${PROJECT_BINARY_DIR}/include/hpn/version.h"
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hpn)

set(HPN_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/hpn)
install(EXPORT hpnTargets NAMESPACE hpn:: DESTINATION ${HPN_CMAKE_DIR})
configure_package_config_file(cmake/hpnConfig.cmake.in
  "${PROJECT_BINARY_DIR}/hpnConfig.cmake" INSTALL_DESTINATION ${HPN_CMAKE_DIR})
write_basic_package_version_file("${PROJECT_BINARY_DIR}/hpnConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/hpnConfig.cmake"
  "${PROJECT_BINARY_DIR}/hpnConfigVersion.cmake" DESTINATION ${HPN_CMAKE_DIR})
