# hpn-mpi: the hpn tool on MPI ranks (Boost.MPI over Open MPI). Only this executable
# links MPI: the library, hpn and the default tests never initialise it.
add_executable(hpn_mpi_tool main.cc mpi_ranks.cc)
set_target_properties(hpn_mpi_tool PROPERTIES OUTPUT_NAME hpn-mpi)
target_link_libraries(hpn_mpi_tool PRIVATE hpn_cli Boost::mpi MPI::MPI_CXX hpn_compile_options)
install(TARGETS hpn_mpi_tool RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
