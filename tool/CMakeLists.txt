# The hpn command-line tool: argument parsing and one study call per command. The
# commands are a library (hpn, hpn-mpi and tests/plugin_world_test.cc link it), the tool
# its main(). Nothing below it (the libraries, the Python module, the fuzzers) links it.

add_library(hpn_cli STATIC
  adapt_command.cc
  command_table.cc
  rollout_command.cc
  assign_command.cc
  demo_command.cc
  flags.cc
  flow_command.cc
  flow_toy_command.cc
  flow_model_commands.cc
  flow_experiment_commands.cc
  generate_command.cc
  import_command.cc
  info_command.cc
  intervene_command.cc
  operator_readout_commands.cc
  model_flags.cc
  past_command.cc
  pixel_command.cc
  pixel_model_commands.cc
  score_command.cc
  scoring_summary.cc
  tool_main.cc
  train_command.cc
  world_flags.cc
)
target_include_directories(hpn_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hpn_cli PUBLIC hpn hpn_models hpn_inference hpn_worlds hpn_studies Boost::program_options
  PRIVATE hpn_compile_options)
hpn_precompile_headers(hpn_cli <boost/program_options.hpp>)

add_executable(hpn_tool main.cc)
set_target_properties(hpn_tool PROPERTIES OUTPUT_NAME hpn)
target_link_libraries(hpn_tool PRIVATE hpn_cli hpn_compile_options)
