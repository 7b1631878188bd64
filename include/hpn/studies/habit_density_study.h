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
// lambda l's key is its shortest decimal, as the ambiguity sweep's scales (FormatScale:
// "0.25", "1", "4").
#ifndef HPN_STUDIES_HABIT_DENSITY_STUDY_H_
#define HPN_STUDIES_HABIT_DENSITY_STUDY_H_

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/inference/reverse_scorer.h"
#include "hpn/internal/json_fields.h"
#include "hpn/models/habits/habit_model.h"
#include "hpn/studies/reverse_scoring_study.h"
#include "hpn/studies/seeded_runs.h"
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

// Reverse scoring's figures at one habit weight lambda.
struct LambdaFigures {
  double mass_gt = 0.0;  // under the correct habit
  double mass_lift = 0.0;
  double habit_specific_lift = 0.0;
  double win_rate = 0.0;

  HPN_JSON_FIELDS(LambdaFigures, mass_gt, mass_lift, habit_specific_lift, win_rate)
};

// One density's habits on one pipeline world (see the header comment).
struct HabitReadout {
  double held_out_log_likelihood = 0.0;
  double operator_id_top1 = 0.0;
  std::map<std::string, LambdaFigures> lambda;  // by FormatScale(l)
  double candidates_per_second = 0.0;

  const LambdaFigures& at(double l) const { return lambda.at(FormatScale(l)); }
  HPN_JSON_FIELDS(HabitReadout, held_out_log_likelihood, operator_id_top1, lambda, candidates_per_second)
};

// A point of a mixture curve: the figures at lambda = 1 with the fit's own.
struct MixturePoint : LambdaFigures {
  double held_out_log_likelihood = 0.0;
  double operator_id_top1 = 0.0;

  static constexpr auto Fields() {
    using hpn::internal::JsonField;
    return std::tuple_cat(LambdaFigures::Fields(),
                          std::tuple{JsonField{"held_out_log_likelihood", &MixturePoint::held_out_log_likelihood},
                                     JsonField{"operator_id_top1", &MixturePoint::operator_id_top1}});
  }
};

// The mixture over its knobs on one pipeline world: by C (its decimal) and by the floor
// (FormatScale).
struct MixtureCurves {
  std::map<std::string, MixturePoint> components;
  std::map<std::string, MixturePoint> min_sigma;

  HPN_JSON_FIELDS(MixtureCurves, components, min_sigma)
};

// The study typed: per density (in options.densities' order) its runs over the pipeline
// seeds, and the mixture's curves; report (kind "habit_densities") is their serialisation:
// {"densities": {"<density>": seeded report, ...}, "lambdas": [...], "mixture_curves":
// seeded report}. Progress: "pipeline seeds".
//
//   HabitDensityStudy s = RunHabitDensityStudy(options);
//   s.of(models::HabitDensity::kMixture).Mean([](const HabitReadout& r) { return r.at(1.0).win_rate; });
struct HabitDensityStudy {
  std::vector<models::HabitDensity> densities;
  std::vector<SeededRuns<HabitReadout>> by_density;
  std::optional<SeededRuns<MixtureCurves>> mixture_curves;  // none when no knob was varied
  nlohmann::json report;

  // Throws std::invalid_argument for a density the study did not run.
  const SeededRuns<HabitReadout>& of(models::HabitDensity density) const;
};
HabitDensityStudy RunHabitDensityStudy(const HabitDensityStudyOptions& options, const StudyContext& context = {});

}  // namespace hpn::studies

#endif  // HPN_STUDIES_HABIT_DENSITY_STUDY_H_
