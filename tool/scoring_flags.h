// The reverse-scoring flags shared by `hpn score` and `hpn demo`: the candidate
// generators and every constant they use, the feasible set, and the intervals.
#ifndef HPN_SRC_CLI_SCORING_FLAGS_H_
#define HPN_SRC_CLI_SCORING_FLAGS_H_

#include <string>

#include "commands.h"

#include "flags.h"
#include "hpn/inference/reverse_scorer.h"
#include "hpn/models/habits/habit_model.h"
#include "hpn/studies/scoring_intervals.h"

namespace hpn::cli {

// hpn score's (and hpn demo's) candidate generators by default.
inline constexpr const char* kDefaultGenerators = "dataset,shuffled,feasible";

// Binds the flags to *options and *intervals (none without intervals: a study that has
// none); the generators stay text in *generators until ApplyScoringFlags parses them.
inline void AddScoringFlags(Flags& flags, inference::ReverseScoringOptions* options, std::string* generators,
                            studies::IntervalOptions* intervals) {
  inference::CandidateOptions& c = options->candidates;
  flags.Add("candidates", &c.num_candidates, "candidates per trial M, the truth included", "num_candidates")
      .Add("generators", generators, "comma list of dataset, shuffled, other_operator, feasible, neighbours, map",
           "generator")
      .Add("ambiguity-scale", &c.ambiguity_scale,
           "feasible pasts' state spread s, in steps of motion: r_i = s * median |z'_i - z_i|", "ambiguity_scale")
      .Add("other-operator-draws", &c.other_operator_draws,
           "other_operator: random same-task, same-phase matches drawn, the nearest kept", "other_operator_draws")
      .Add("map-lambda", &c.map_lambda, "map: the pooled habit's weight in the MAP past", "map_lambda")
      .Add("map-prior-sigma", &c.map_prior_sigma, "map: the state prior's scale around z' (state units)",
           "map_prior_sigma")
      .Add("solver-iterations", &c.solver.max_iterations, "feasible / neighbours / map solves: Ceres iterations",
           "max_iterations")
      .Add("solver-function-tolerance", &c.solver.function_tolerance, "feasible / neighbours / map solves: relative cost decrease that stops one",
           "function_tolerance")
      .Add("solver-gradient-tolerance", &c.solver.gradient_tolerance, "feasible / neighbours / map solves: gradient max-norm that stops one",
           "gradient_tolerance")
      .Add("solver-parameter-tolerance", &c.solver.parameter_tolerance, "feasible / neighbours / map solves: relative step that stops one",
           "parameter_tolerance")
      .Add("solver-cost-tolerance", &c.solver.cost_tolerance,
           "feasible / neighbours solves (batched): a cost at or below this is solved", "cost_tolerance")
      .Add("trials", &options->num_trials, "trials per seed (targets drawn from the data)", "num_trials")
      .Add("lambda", &options->lambda, "habit weight")
      .Add("neighbour-tries", &c.neighbour_tries,
           "neighbours: nearest other-episode states solved per slot (the nearest that reach z' are kept)",
           "neighbour_tries")
      .Add("feasible-probability", &c.feasible_probability,
           "coverage of the physics-feasible set F (neighbours' reach, gt_feasible, effective_chance)",
           "feasible_probability")
      .Add("calibration-threshold", &options->calibration_threshold,
           "warn when fewer of the scored true transitions than this lie inside F (f's noise does not fit the data)",
           "calibration_threshold");
  if (intervals == nullptr) return;  // a study without intervals
  flags.Add("bootstrap", &intervals->resamples, "bootstrap resamples of the intervals", "resamples")
      .Add("interval-level", &intervals->level, "level of the intervals", "level");
}

// Parses the generators and validates everything; errors name the flag.
inline void ApplyScoringFlags(const Flags& flags, inference::ReverseScoringOptions* options,
                              const std::string& generators, studies::IntervalOptions* intervals) {
  flags.Check([&] {
    options->candidates.generators = inference::ParseCandidateGenerators(generators);
    options->Validate();
    if (intervals != nullptr) intervals->Validate();
  });
}

// --chunk and --precision of the batched evaluation (hpn score); the precision stays text
// in *precision until ApplyBatchFlags parses it.
inline void AddBatchFlags(Flags& flags, inference::ReverseScoringOptions* options, std::string* precision) {
  flags.Add("chunk", &options->chunk_size, "trials scored per batch (bounds memory)", "chunk_size")
      .Add("precision", precision, "float32 or float64 network evaluation");
}
inline void ApplyBatchFlags(const Flags& flags, inference::ReverseScoringOptions* options, const std::string& precision) {
  flags.Check([&] { options->precision = inference::ParsePrecision(precision); });
}

// hpn score's scoring options from its flags alone (generators and their constants, the
// feasible set, trials, lambda, intervals, chunk, precision): the Python module's
// hpn.score and hpn.draw_candidates parse their keyword arguments through this, so they
// take exactly hpn score's flags. Throws UsageError for anything else.
inline void ParseScoringOptions(const Args& args, inference::ReverseScoringOptions* options,
                                studies::IntervalOptions* intervals) {
  std::string generators = kDefaultGenerators, precision = "float64";
  Flags flags("score", "[scoring options]");
  AddScoringFlags(flags, options, &generators, intervals);
  AddBatchFlags(flags, options, &precision);
  flags.Parse(args);
  ApplyBatchFlags(flags, options, precision);
  ApplyScoringFlags(flags, options, generators, intervals);
}

// What a scoring report's config says of its habit models and state prior (hpn score
// and the Python module's hpn.score write the same keys).
inline void RecordScoringModels(nlohmann::json& config, const models::HabitModel& habits,
                                const models::HabitModel* pooled, const std::string& state_prior_path) {
  config["habit_density"] = models::ToString(habits.density());
  if (pooled != nullptr) config["pooled_habit_density"] = models::ToString(pooled->density());
  config["state_prior_model"] = state_prior_path;
}

}  // namespace hpn::cli

#endif  // HPN_SRC_CLI_SCORING_FLAGS_H_
