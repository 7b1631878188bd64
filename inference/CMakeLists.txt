# hpn_inference: factors, posterior, scoring, optimisers, integrators.
add_library(hpn_inference
  candidates.cc
  constrained_solvers.cc
  cvode_integrator.cc
  flow_adaptation.cc
  flow_sampling.cc
  flow_toy_experiment.cc
  fingerprint.cc
  interventions.cc
  multistep.cc
  past_solvers.cc
  posterior.cc
  reverse_scorer.cc
)
add_library(hpn::inference ALIAS hpn_inference)
target_link_libraries(hpn_inference
  PUBLIC hpn hpn_models Ceres::ceres
  PRIVATE TBB::tbb Boost::headers PkgConfig::IPOPT PkgConfig::LEMON
    SUNDIALS::cvodes SUNDIALS::nvecserial SUNDIALS::sunlinsolspgmr SUNDIALS::sunnonlinsolfixedpoint $<BUILD_INTERFACE:hpn_compile_options>)
