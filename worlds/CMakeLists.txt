# hpn_worlds: the World seam (hpn/worlds/world.h) and the registry of worlds by name
# (hpn/worlds/world_registry.h) with hpn's own, arm7, stack and robomimic, over the
# simulators in hpn_models. The studies, the tool and Python make worlds through it.
add_library(hpn_worlds
  arm7.cc
  option_values.cc
  robomimic.cc
  stack.cc
  world.cc
  world_registry.cc
)
add_library(hpn::worlds ALIAS hpn_worlds)
target_link_libraries(hpn_worlds
  PUBLIC hpn hpn_models
  PRIVATE $<BUILD_INTERFACE:hpn_compile_options>)
hpn_precompile_headers(hpn_worlds)
