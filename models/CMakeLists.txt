# hpn_models: worlds, dynamics, habit and flow models.
# The stack world's MJCF scene, embedded as text (edit models/stack/stack.xml).
file(READ "${CMAKE_CURRENT_SOURCE_DIR}/stack/stack.xml" HPN_STACK_MJCF)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/stack/stack.xml")
configure_file("${PROJECT_SOURCE_DIR}/cmake/stack_mjcf.cc.in" "${CMAKE_CURRENT_BINARY_DIR}/stack_mjcf.cc" @ONLY)

add_library(hpn_models
  "${CMAKE_CURRENT_BINARY_DIR}/stack_mjcf.cc"
  stack_operator.cc
  stack_physics.cc
  stack_task.cc
  stack_world.cc
  stack_world_json.cc
  arm7_dynamics.cc
  arm7_operator.cc
  arm7_task.cc
  arm7_world.cc
  adaptation.cc
  block_predictor.cc
  diagonal_gaussian.cc
  flow_matching.cc
  flow_model.cc
  dynamics_model.cc
  habit_model.cc
  mlp.cc
  model_io.cc
  model_training.cc
  normalizer.cc
  linear_assignment.cc
  louo.cc
  optimal_transport.cc
  physics_flow.cc
  regression_network.cc
  regression_objective.cc
  toy_distributions.cc
  trainer.cc
  velocity_field.cc
)
add_library(hpn::models ALIAS hpn_models)
target_link_libraries(hpn_models
  PUBLIC hpn
  PRIVATE PkgConfig::LEMON mujoco::mujoco TBB::tbb $<BUILD_INTERFACE:hpn_compile_options>)
