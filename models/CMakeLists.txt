# hpn_models: worlds, dynamics, habit and flow models.
add_library(hpn_models
  arm7_dynamics.cc
  arm7_operator.cc
  arm7_task.cc
  arm7_world.cc
  adaptation.cc
  diagonal_gaussian.cc
  dynamics_model.cc
  habit_model.cc
  mlp.cc
  model_io.cc
  model_training.cc
  normalizer.cc
  optimal_transport.cc
  regression_network.cc
  regression_objective.cc
  trainer.cc
)
add_library(hpn::models ALIAS hpn_models)
target_link_libraries(hpn_models
  PUBLIC hpn
  PRIVATE PkgConfig::LEMON $<BUILD_INTERFACE:hpn_compile_options>)
