# hpn_models: worlds, dynamics, habit and flow models.
add_library(hpn_models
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
  PRIVATE PkgConfig::LEMON $<BUILD_INTERFACE:hpn_compile_options>)
