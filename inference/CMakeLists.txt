# hpn_inference: factors, posterior, scoring, optimisers, integrators.
add_library(hpn_inference
  posterior.cc
)
add_library(hpn::inference ALIAS hpn_inference)
target_link_libraries(hpn_inference
  PUBLIC hpn hpn_models
  PRIVATE $<BUILD_INTERFACE:hpn_compile_options>)
