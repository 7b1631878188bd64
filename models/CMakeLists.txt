# hpn_models: worlds, dynamics, habit and flow models.
add_library(hpn_models
  arm7_dynamics.cc
  arm7_operator.cc
  arm7_task.cc
  arm7_world.cc
)
add_library(hpn::models ALIAS hpn_models)
target_link_libraries(hpn_models
  PUBLIC hpn
  PRIVATE $<BUILD_INTERFACE:hpn_compile_options>)
