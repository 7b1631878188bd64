# hpn_studies: the studies of docs/method.md §2-5 as library calls (seeded repeats, report
# stamping, the study world), between the libraries and the front ends: the hpn tool and
# the notebooks both call these.
add_library(hpn_studies
  adaptation_studies.cc
  cross_task_study.cc
  habit_density_study.cc
  matched_state_study.cc
  outcomes.cc
  flow_adaptation.cc
  flow_studies.cc
  flow_toy_experiment.cc
  host_boundary_study.cc
  past_studies.cc
  posterior_metrics.cc
  pixel_physics.cc
  pixel_studies.cc
  readout_studies.cc
  reverse_scoring_study.cc
  scoring_corpus.cc
  scoring_intervals.cc
  scoring_option_table.cc
  seeded_runs.cc
  stack_studies.cc
  study_world.cc
)
add_library(hpn::studies ALIAS hpn_studies)
target_link_libraries(hpn_studies
  PUBLIC hpn hpn_models hpn_inference hpn_worlds
  PRIVATE TBB::tbb $<BUILD_INTERFACE:hpn_compile_options>)
hpn_precompile_headers(hpn_studies)
