#include "hpn/studies/habit_density_study.h"

#include <chrono>
#include <cmath>
#include <map>
#include <utility>

#include "hpn/inference/candidate_scorer.h"
#include "hpn/internal/check.h"
#include "hpn/models/model_training.h"
#include "hpn/studies/reverse_scoring_study.h"
#include "hpn/studies/seeded_runs.h"

namespace hpn::studies {

void HabitDensityStudyOptions::Validate() const {
  constexpr const char* kFunction = "HabitDensityStudyOptions";
  world.Validate();
  scoring.Validate();
  CheckSeeds(seeds);
  if (densities.empty()) hpn::internal::ThrowInvalidArgument(kFunction, "densities", "is empty: name at least one.");
  if (lambdas.empty()) hpn::internal::ThrowInvalidArgument(kFunction, "lambdas", "is empty: name at least one.");
  for (double l : lambdas) hpn::internal::CheckNonNegative(kFunction, "lambdas", l);
  for (int c : mixture_components) hpn::internal::CheckPositive(kFunction, "mixture_components", c);
  for (double m : mixture_min_sigmas) hpn::internal::CheckPositive(kFunction, "mixture_min_sigmas", m);
}

nlohmann::json HabitDensityStudyOptions::ToJson() const {
  nlohmann::json names = nlohmann::json::array();
  for (models::HabitDensity d : densities) names.push_back(models::ToString(d));
  nlohmann::json j = {{"world", world.ToJson()},
                      {"scoring", scoring.ToJson()},
                      {"densities", names},
                      {"lambdas", lambdas},
                      {"components", world.habit_spec.components},
                      {"min_sigma", world.habit_spec.min_sigma},
                      {"flow_tolerance", world.habit_spec.flow_tolerance},
                      {"flow", world.habit_training.flow.ToJson()},
                      {"mixture_components", mixture_components},
                      {"mixture_min_sigmas", mixture_min_sigmas},
                      {"seeds", seeds}};
  return j;
}

namespace {

// Candidates per second of the batched scorer on the study's own trials: repeated until
// a quarter of a second has passed, so one pass's jitter does not decide it.
double CandidatesPerSecond(const models::DynamicsModel& f, const models::HabitModel& habits,
                           const models::HabitModel& pooled, const Dataset& test,
                           const inference::ReverseScoringOptions& options) {
  const TransitionTable table = test.Flatten();
  const inference::CandidateSampler sampler(table, f, pooled, inference::ActionGuess::FromMetadata(test.metadata),
                                            options.candidates);
  const inference::DrawnTrials drawn = inference::DrawTrials(sampler, table.size(), options);
  const inference::CandidateScorer scorer(f, habits, pooled, options.precision);
  std::vector<const inference::CandidateSet*> sets;
  Eigen::MatrixXd next(table.next_states.rows(), drawn.sets.size()), u(table.commands.rows(), drawn.sets.size());
  int64_t candidates = 0;
  for (size_t i = 0; i < drawn.sets.size(); ++i) {
    sets.push_back(&drawn.sets[i]);
    next.col(static_cast<Eigen::Index>(i)) = table.next_states.col(drawn.targets[i]);
    u.col(static_cast<Eigen::Index>(i)) = table.commands.col(drawn.targets[i]);
    candidates += drawn.sets[i].size();
  }
  const auto start = std::chrono::steady_clock::now();
  int64_t scored = 0;
  double seconds = 0.0;
  do {
    scorer.Score(sets, next, u);
    scored += candidates;
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  } while (seconds < 0.25);
  return static_cast<double>(scored) / seconds;
}

// The figures of habits of `spec` (per operator and pooled, trained on the world's train
// side from `seed`) on its test side, at each of `lambdas`; with the scorer's throughput
// when `timed` (else NaN).
HabitReadout Readout(const HabitDensityStudyOptions& options, const StudyWorld& w, models::HabitSpec spec,
                     uint64_t seed, const std::vector<double>& lambdas, bool timed) {
  models::HabitTraining training = options.world.habit_training;
  training.train.seed = seed;
  const models::HabitModel habits = models::FitHabitModel(w.split.train, spec, training).model;
  spec.pooled = true;
  const models::HabitModel pooled = models::FitHabitModel(w.split.train, spec, training).model;

  HabitReadout run;
  run.held_out_log_likelihood = inference::OwnOperatorLogLikelihood(habits, w.split.test);
  run.operator_id_top1 = inference::IdentifyOperators(habits, w.split.test).top1;
  inference::ReverseScoringOptions scoring = options.scoring;
  scoring.seed = seed;
  const std::vector<inference::ReverseScoringResult> results =
      inference::ScoreReverseAtLambdas(*w.f, habits, pooled, w.split.test, scoring, lambdas);
  for (size_t l = 0; l < lambdas.size(); ++l) {
    const inference::ReverseScoringResult& r = results[l];
    run.lambda[FormatScale(lambdas[l])] = {r.mass_gt_correct_habit, r.mass_lift, r.habit_specific_lift, r.win_rate};
  }
  run.candidates_per_second =
      timed ? CandidatesPerSecond(*w.f, habits, pooled, w.split.test, scoring) : std::nan("");
  return run;
}

// The mixture's figures at lambda = 1 over its two knobs, each varied from the headline
// spec. Each (C, floor) is trained once: the headline mixture's own run (when the study
// scored it at lambda = 1; the same seed gives the same models and figures) serves its
// point of both curves.
MixtureCurves MixtureCurvesOf(const HabitDensityStudyOptions& options, const StudyWorld& w, uint64_t seed,
                              const HabitReadout* headline) {
  models::HabitSpec spec = options.world.habit_spec;
  spec.density = models::HabitDensity::kMixture;
  const std::string one = FormatScale(1.0);
  std::map<std::pair<int, double>, HabitReadout> runs;
  if (headline != nullptr && headline->lambda.contains(one)) runs[{spec.components, spec.min_sigma}] = *headline;
  const auto at_one = [&](const models::HabitSpec& s) {
    auto [it, fresh] = runs.try_emplace({s.components, s.min_sigma});
    if (fresh) it->second = Readout(options, w, s, seed, {1.0}, false);
    const HabitReadout& r = it->second;
    MixturePoint point;
    static_cast<LambdaFigures&>(point) = r.lambda.at(one);
    point.held_out_log_likelihood = r.held_out_log_likelihood;
    point.operator_id_top1 = r.operator_id_top1;
    return point;
  };
  MixtureCurves curves;
  for (int c : options.mixture_components) {
    models::HabitSpec s = spec;
    s.components = c;
    curves.components[std::to_string(c)] = at_one(s);
  }
  for (double m : options.mixture_min_sigmas) {
    models::HabitSpec s = spec;
    s.min_sigma = m;
    curves.min_sigma[FormatScale(m)] = at_one(s);
  }
  return curves;
}

}  // namespace

HabitDensityStudy RunHabitDensityStudy(const HabitDensityStudyOptions& options, const StudyContext& context) {
  options.Validate();
  std::vector<std::vector<HabitReadout>> per_density(options.densities.size());
  std::vector<MixtureCurves> per_curve;
  int64_t done = 0;
  for (uint64_t seed : options.seeds) {
    const StudyWorld w = MakeStudyWorld(options.world, seed, {.f = true});
    const HabitReadout* headline_mixture = nullptr;
    for (size_t d = 0; d < options.densities.size(); ++d) {
      models::HabitSpec spec = options.world.habit_spec;
      spec.density = options.densities[d];
      per_density[d].push_back(Readout(options, w, spec, seed, options.lambdas, true));
      if (options.densities[d] == models::HabitDensity::kMixture) headline_mixture = &per_density[d].back();
    }
    if (!options.mixture_components.empty() || !options.mixture_min_sigmas.empty()) {
      per_curve.push_back(MixtureCurvesOf(options, w, seed, headline_mixture));
    }
    context.Progress("pipeline seeds", ++done, static_cast<int64_t>(options.seeds.size()));
  }
  HabitDensityStudy out;
  out.densities = options.densities;
  out.report = {{"lambdas", options.lambdas}, {"densities", nlohmann::json::object()}};
  for (size_t d = 0; d < options.densities.size(); ++d) {
    out.by_density.push_back(SeededRunsOf(std::move(per_density[d]), options.seeds, SeedScope::kPipeline));
    out.report["densities"][models::ToString(options.densities[d])] = out.by_density.back().report;
  }
  if (!per_curve.empty()) {
    out.mixture_curves = SeededRunsOf(std::move(per_curve), options.seeds, SeedScope::kPipeline);
    out.report["mixture_curves"] = out.mixture_curves->report;
  }
  StampReport(out.report, "habit_densities", context.command, options.ToJson());
  return out;
}

const SeededRuns<HabitReadout>& HabitDensityStudy::of(models::HabitDensity density) const {
  for (size_t d = 0; d < densities.size(); ++d) {
    if (densities[d] == density) return by_density[d];
  }
  hpn::internal::ThrowInvalidArgument("HabitDensityStudy::of", "density",
                                      std::string("is ") + models::ToString(density) +
                                          ", which the study did not run; add it to HabitDensityStudyOptions::densities.");
}

}  // namespace hpn::studies
