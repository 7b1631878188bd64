# hpn_densities: the vocabulary of probability that models and inference share -- the
# diagonal Gaussian noise model, the mixture head, the state prior's density, and a model's
# prediction and log-density on column blocks. Below models, so inference needs no model.
add_library(hpn_densities
  block_predictor.cc
  diagonal_gaussian.cc
  mixture_head.cc
  state_density.cc
)
add_library(hpn::densities ALIAS hpn_densities)
target_link_libraries(hpn_densities PUBLIC hpn PRIVATE $<BUILD_INTERFACE:hpn_compile_options>)
