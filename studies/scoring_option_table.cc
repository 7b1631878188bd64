#include "hpn/studies/scoring_option_table.h"

namespace hpn::studies {

namespace {

inference::CandidateOptions& Candidates(const ScoringTargets& to) { return to.options->candidates; }

}  // namespace

const std::vector<ScoringOption>& ScoringOptionTable() {
  using G = ScoringOptionGroup;
  static const std::vector<ScoringOption> kTable = {
      {"candidates", "candidates per trial M, the truth included", "num_candidates", G::kScoring,
       [](const ScoringTargets& to) { return &Candidates(to).num_candidates; }},
      {"generators", "comma list of dataset, shuffled, other_operator, feasible, neighbours, map", "generator",
       G::kScoring, [](const ScoringTargets& to) { return to.generators; }},
      {"ambiguity-scale", "feasible pasts' state spread s, in steps of motion: r_i = s * median |z'_i - z_i|",
       "ambiguity_scale", G::kScoring, [](const ScoringTargets& to) { return &Candidates(to).ambiguity_scale; }},
      {"other-operator-draws", "other_operator: random same-task, same-phase matches drawn, the nearest kept",
       "other_operator_draws", G::kScoring,
       [](const ScoringTargets& to) { return &Candidates(to).other_operator_draws; }},
      {"map-lambda", "map: the pooled habit's weight in the MAP past", "map_lambda", G::kScoring,
       [](const ScoringTargets& to) { return &Candidates(to).map_lambda; }},
      {"map-prior-sigma", "map: the state prior's scale around z' (state units)", "map_prior_sigma", G::kScoring,
       [](const ScoringTargets& to) { return &Candidates(to).map_prior_sigma; }},
      {"solver-iterations", "feasible / neighbours / map solves: Ceres iterations", "max_iterations", G::kScoring,
       [](const ScoringTargets& to) { return &Candidates(to).solver.max_iterations; }},
      {"solver-function-tolerance", "feasible / neighbours / map solves: relative cost decrease that stops one",
       "function_tolerance", G::kScoring,
       [](const ScoringTargets& to) { return &Candidates(to).solver.function_tolerance; }},
      {"solver-gradient-tolerance", "feasible / neighbours / map solves: gradient max-norm that stops one",
       "gradient_tolerance", G::kScoring,
       [](const ScoringTargets& to) { return &Candidates(to).solver.gradient_tolerance; }},
      {"solver-parameter-tolerance", "feasible / neighbours / map solves: relative step that stops one",
       "parameter_tolerance", G::kScoring,
       [](const ScoringTargets& to) { return &Candidates(to).solver.parameter_tolerance; }},
      {"solver-cost-tolerance", "feasible / neighbours solves (batched): a cost at or below this is solved",
       "cost_tolerance", G::kScoring, [](const ScoringTargets& to) { return &Candidates(to).solver.cost_tolerance; }},
      {"trials", "trials per seed (targets drawn from the data)", "num_trials", G::kScoring,
       [](const ScoringTargets& to) { return &to.options->num_trials; }},
      {"lambda", "habit weight", "", G::kScoring, [](const ScoringTargets& to) { return &to.options->lambda; }},
      {"neighbour-tries", "neighbours: nearest other-episode states solved per slot (the nearest that reach z' are kept)",
       "neighbour_tries", G::kScoring, [](const ScoringTargets& to) { return &Candidates(to).neighbour_tries; }},
      {"feasible-probability",
       "coverage of the physics-feasible set F (neighbours' reach, gt_feasible, effective_chance)",
       "feasible_probability", G::kScoring,
       [](const ScoringTargets& to) { return &Candidates(to).feasible_probability; }},
      {"calibration-threshold",
       "warn when fewer of the scored true transitions than this lie inside F (f's noise does not fit the data)",
       "calibration_threshold", G::kScoring,
       [](const ScoringTargets& to) { return &to.options->calibration_threshold; }},
      {"bootstrap", "bootstrap resamples of the intervals", "resamples", G::kIntervals,
       [](const ScoringTargets& to) { return &to.intervals->resamples; }},
      {"interval-level", "level of the intervals", "level", G::kIntervals,
       [](const ScoringTargets& to) { return &to.intervals->level; }},
      {"chunk", "trials scored per batch (bounds memory)", "chunk_size", G::kBatch,
       [](const ScoringTargets& to) { return &to.options->chunk_size; }},
      {"precision", "float32 or float64 network evaluation", "", G::kBatch,
       [](const ScoringTargets& to) { return to.precision; }},
  };
  return kTable;
}

void ApplyScoringOptions(const ScoringTargets& to) {
  if (to.precision != nullptr) to.options->precision = ParsePrecision(*to.precision);
  to.options->candidates.generators = inference::ParseCandidateGenerators(*to.generators);
  to.options->Validate();
  if (to.intervals != nullptr) to.intervals->Validate();
}

void RecordScoringModels(nlohmann::json& config, const models::HabitModel& habits, const models::HabitModel* pooled,
                         const std::string& state_prior_path) {
  config["habit_density"] = models::ToString(habits.density());
  if (pooled != nullptr) config["pooled_habit_density"] = models::ToString(pooled->density());
  config["state_prior_model"] = state_prior_path;
}

}  // namespace hpn::studies
