// hpn/studies/habit_density_study.h: which habit density ranks pasts best, at which prior
// weight lambda, and at what cost per candidate (docs/method.md §2).
//
// Per pipeline seed: the world, its split and f, as every study; then, per density
// (gaussian, mixture, flow), the per-operator and pooled habit models of that density on the
// train side, and on the test side
//
//   held_out_log_likelihood   mean over test transitions of log p(a | z, u, k_true),
//                             nats per action (constants kept, so densities compare)
//   operator_id_top1          per test episode
//   lambda.<l>                mass_gt (correct habit), mass_lift, habit_specific_lift and
//                             win_rate of reverse scoring at habit weight lambda = l (the
//                             same trials and candidates for every l)
//   candidates_per_second     the batched scorer's candidates per second (physics, every
//                             operator's habit and the pooled one), timed on this run's
//                             machine: a measurement, not a figure a seed reproduces
//
// and the mixture's figures at lambda = 1 over its knobs, the number of components C and
// the scale floor (mixture_curves), each varied from the headline spec.
//
//   HabitDensityStudyOptions o;            // gaussian, mixture and flow, lambda 0 .. 4
//   nlohmann::json r = RunHabitDensityStudy(o);
//   r["densities"]["mixture"]["lambda"]["1"]["win_rate"];
#ifndef HPN_STUDIES_HABIT_DENSITY_STUDY_H_
#define HPN_STUDIES_HABIT_DENSITY_STUDY_H_

#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/inference/reverse_scorer.h"
#include "hpn/models/habits/habit_model.h"
#include "hpn/studies/study_context.h"
#include "hpn/studies/study_world.h"

namespace hpn::studies {

struct HabitDensityStudyOptions {
  StudyWorldOptions world = StudyWorldOptions::Default();  // its habit_spec sets the mixture's C and floor
  inference::ReverseScoringOptions scoring;
  std::vector<models::HabitDensity> densities = {models::HabitDensity::kGaussian, models::HabitDensity::kMixture,
                                                 models::HabitDensity::kFlow};
  std::vector<double> lambdas = {0.0, 0.25, 0.5, 1.0, 2.0, 4.0};
  // The mixture's knobs as curves at lambda = 1 (each varied from world.habit_spec; empty: none).
  std::vector<int> mixture_components = {1, 2, 3, 5};
  std::vector<double> mixture_min_sigmas = {0.001, 0.01, 0.1};
  std::vector<uint64_t> seeds = {0, 1, 2};  // pipeline seeds

  void Validate() const;
  nlohmann::json ToJson() const;
};

// Kind "habit_densities": {"densities": {"<density>": seeded report, ...}, "lambdas": [...],
// "mixture_curves": seeded report {"components": {"<C>": figures}, "min_sigma": {"<m>": figures}}}
// (figures at lambda = 1: mass_gt, mass_lift, habit_specific_lift, win_rate,
// held_out_log_likelihood, operator_id_top1);
// lambda l's key is its shortest decimal, as the ambiguity sweep's scales (FormatScale:
// "0.25", "1", "4"). Progress: "pipeline seeds".
nlohmann::json RunHabitDensityStudy(const HabitDensityStudyOptions& options, const StudyContext& context = {});

}  // namespace hpn::studies

#endif  // HPN_STUDIES_HABIT_DENSITY_STUDY_H_
