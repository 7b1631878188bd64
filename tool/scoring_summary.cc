#include "scoring_summary.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "commands.h"
#include "model_flags.h"

namespace hpn::cli {

namespace {

using studies::ScoringRun;

// "[0.412, 0.470]" or "" without an interval.
std::string IntervalText(const std::optional<Interval>& interval) {
  return interval ? "[" + Figure(interval->low) + ", " + Figure(interval->high) + "]" : "";
}

// One generator's figures in a run (they are there for every generator scored).
const inference::ReverseScoringResult& Generator(const ScoringRun& run, const std::string& name) {
  for (const inference::GeneratorScoring& g : run.result.by_generator) {
    if (g.generator == name) return g.result;
  }
  throw std::logic_error("scoring summary: no figures of generator " + name);
}

}  // namespace

void PrintScoringSummary(std::FILE* out, const studies::ScoringRuns& scoring) {
  const ScoringRun& first = scoring.runs.front();
  const int num_seeds = static_cast<int>(scoring.seeds.size());
  std::string generators;
  for (inference::CandidateGenerator g : scoring.options.candidates.generators) {
    generators += (generators.empty() ? "" : ", ") + std::string(ToString(g));
  }
  std::fprintf(out, "reverse scoring: M = %d candidates (%s; ambiguity scale %s), %d trials x %d seeds\n",
               first.result.num_candidates, generators.c_str(),
               Figure(scoring.options.candidates.ambiguity_scale, "%g").c_str(),
               static_cast<int>(first.result.trials.size()), num_seeds);
  const std::string level = Figure(100.0 * scoring.intervals.level, "%.0f%%") + " interval";
  std::fprintf(out, "  (std: sample std over %d seeds redrawing the %s; intervals: bootstrap over test episodes)\n",
               num_seeds, std::string(ToString(scoring.scope)).c_str());
  std::fprintf(out, "  %-44s %8s %8s   %s\n", "", "mean", "std", level.c_str());
  const char* format = "%.3f";
  // A figure of every run: its mean, and its std (none for one seed, or for a count every seed shares).
  const auto row = [&](const char* name, const auto& figure, const std::string& extra = "", bool count = false) {
    const MeanAndStd m = scoring.Summary(figure);
    const bool shared = count && m.std == 0.0;
    const std::string spread = std::isfinite(m.std) && !shared ? Figure(m.std) : "";
    std::fprintf(out, "  %-44s %8s %8s   %s\n", name, Figure(m.mean, format).c_str(), spread.c_str(), extra.c_str());
  };
  const auto of = [](double inference::ReverseScoringResult::*field) {
    return [field](const ScoringRun& r) { return r.result.*field; };
  };
  using R = inference::ReverseScoringResult;
  row("mass on true past: physics_only", of(&R::mass_gt_physics_only));
  row("mass on true past: correct_habit", of(&R::mass_gt_correct_habit));
  row("mass on true past: wrong_habit", of(&R::mass_gt_wrong_habit));
  row("mass on true past: pooled_habit", of(&R::mass_gt_pooled_habit));
  row("mass lift (correct - physics only)", &ScoringRun::mass_lift, IntervalText(scoring.intervals.mass_lift));
  row("habit-specific lift (correct - pooled)", &ScoringRun::habit_specific_lift,
      IntervalText(scoring.intervals.habit_specific_lift));
  const std::optional<bool> above = scoring.intervals.win_rate_above_half();
  row("win rate (correct vs wrong prior)", &ScoringRun::win_rate,
      IntervalText(scoring.intervals.win_rate) + (above ? (*above ? "  above 1/2" : "  not above 1/2") : ""));
  row("top1: physics only", of(&R::top1_physics_only));
  row("top1: correct habit", of(&R::top1_correct_habit));
  row("effective chance 1/|F + truth|", of(&R::effective_chance), "the top1 baseline");
  row("top1 chance 1/M", of(&R::top1_chance));
  row("true past feasible (chi2)", of(&R::gt_feasible));
  row("physics calibration (test set in F)", of(&R::physics_calibration));
  row("operator id top1 (per episode)", &ScoringRun::operator_id_top1,
      IntervalText(scoring.intervals.operator_id_top1) + "  chance 1/K " + Figure(first.identification.chance));
  const bool neighbours = std::all_of(scoring.runs.begin(), scoring.runs.end(),
                                      [](const ScoringRun& r) { return std::isfinite(r.result.neighbours_fill); });
  if (neighbours) {
    row("neighbours slots filled (a state reaching z')", of(&R::neighbours_fill),
        "mean set size " + Figure(scoring.Mean(of(&R::mean_candidates)), "%.1f"));
  }
  format = "%.1f";
  row("solver failures per seed (feasible, map)",
      [](const ScoringRun& r) { return static_cast<double>(r.result.solver_failures); }, "", /*count=*/true);
  if (first.result.by_generator.empty()) return;
  std::fprintf(out, "  each generator alone (its candidates and the truth):\n");
  std::fprintf(out, "    %-16s %8s %8s %8s %8s %8s\n", "generator", "lift", "specific", "win rate", "eff.ch.",
               "phys mass");
  for (const inference::GeneratorScoring& g : first.result.by_generator) {
    const auto figure = [&g](double R::*field) {
      return [&g, field](const ScoringRun& r) { return Generator(r, g.generator).*field; };
    };
    std::fprintf(out, "    %-16s %8s %8s %8s %8s %8s   (lift std %s)\n", g.generator.c_str(),
                 Figure(scoring.Mean(figure(&R::mass_lift)), "%+.3f").c_str(),
                 Figure(scoring.Mean(figure(&R::habit_specific_lift)), "%+.3f").c_str(),
                 Figure(scoring.Mean(figure(&R::win_rate))).c_str(),
                 Figure(scoring.Mean(figure(&R::effective_chance))).c_str(),
                 Figure(scoring.Mean(figure(&R::mass_gt_physics_only))).c_str(),
                 Figure(scoring.Std(figure(&R::mass_lift))).c_str());
  }
}

void PrintReportWarnings(const nlohmann::json& report) {
  if (!report.contains("warnings")) return;
  for (const nlohmann::json& w : report["warnings"]) {
    std::fprintf(stderr, "hpn %s: warning: %s\n", CurrentCommand().c_str(), w.get<std::string>().c_str());
  }
}

}  // namespace hpn::cli
