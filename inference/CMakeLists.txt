# hpn_inference: factors, posterior, candidates and scoring, the past solvers, operator
# assignment, interventions: inference over any model of the concepts (model_concepts.h).
add_library(hpn_inference
  candidate_scorer.cc
  candidates.cc
  factors.cc
  feasible_set.cc
  fingerprint.cc
  interventions.cc
  inverse_dynamics.cc
  ipopt_past_solver.cc
  ipopt_support.cc
  multistep.cc
  operator_assignment.cc
  past_problem.cc
  past_solvers.cc
  posterior.cc
  predictive_spread.cc
  reverse_scorer.cc
  scoring_metrics.cc
  trial_metrics.cc
)
add_library(hpn::inference ALIAS hpn_inference)
target_link_libraries(hpn_inference
  PUBLIC hpn hpn_densities Ceres::ceres
  PRIVATE hpn_models TBB::tbb Boost::headers PkgConfig::IPOPT PkgConfig::LEMON
    $<BUILD_INTERFACE:hpn_compile_options>)
hpn_precompile_headers(hpn_inference)
