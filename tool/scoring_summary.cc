#include "scoring_summary.h"

#include <string>

#include "commands.h"
#include "model_flags.h"

namespace hpn::cli {

namespace {

// "[0.412, 0.47]" or "" where the report has no interval for the key.
std::string IntervalText(const nlohmann::json& intervals, const char* key) {
  if (!intervals.is_object() || !intervals.contains(key) || !intervals[key].is_array()) return "";
  return "[" + Figure(intervals[key][0]) + ", " + Figure(intervals[key][1]) + "]";
}

const nlohmann::json& At(const nlohmann::json& j, const char* a, const char* b = nullptr) {
  static const nlohmann::json kNull;
  if (!j.is_object() || !j.contains(a)) return kNull;
  if (b == nullptr) return j[a];
  return j[a].is_object() && j[a].contains(b) ? j[a][b] : kNull;
}

}  // namespace

void PrintScoringSummary(std::FILE* out, const nlohmann::json& r) {
  const nlohmann::json& s = r["std"];
  const nlohmann::json& ci = At(r, "intervals");
  const nlohmann::json& config = r["config"].contains("scoring") ? r["config"]["scoring"] : r["config"];
  std::string generators;
  for (const auto& g : config["generators"]) generators += (generators.empty() ? "" : ", ") + g.get<std::string>();
  std::fprintf(out, "reverse scoring: M = %d candidates (%s; ambiguity scale %s), %d trials x %d seeds\n",
               r["num_candidates"].get<int>(), generators.c_str(), Figure(config["ambiguity_scale"], "%g").c_str(),
               r["num_trials"].get<int>(), r["num_seeds"].get<int>());
  const std::string level =
      At(ci, "level").is_number() ? Figure(100.0 * ci["level"].get<double>(), "%.0f%%") + " interval" : "";
  std::fprintf(out, "  (std: sample std over %d seeds redrawing the %s; intervals: bootstrap over test episodes)\n",
               r["num_seeds"].get<int>(), r["std_over"].get<std::string>().c_str());
  std::fprintf(out, "  %-44s %8s %8s   %s\n", "", "mean", "std", level.c_str());
  const char* format = "%.3f";
  const auto row = [&](const char* name, const nlohmann::json& mean, const nlohmann::json& sd,
                       const std::string& extra = "") {
    // No std: a constant (a count every seed shares) or one seed.
    const std::string spread = sd.is_number() ? Figure(sd) : "";
    std::fprintf(out, "  %-44s %8s %8s   %s\n", name, Figure(mean, format).c_str(), spread.c_str(), extra.c_str());
  };
  for (const char* prior : {"physics_only", "correct_habit", "wrong_habit", "pooled_habit"}) {
    const std::string name = std::string("mass on true past: ") + prior;
    row(name.c_str(), At(r, "mass_gt", prior), At(s, "mass_gt", prior));
  }
  row("mass lift (correct - physics only)", r["mass_lift"], At(s, "mass_lift"), IntervalText(ci, "mass_lift"));
  row("habit-specific lift (correct - pooled)", r["habit_specific_lift"], At(s, "habit_specific_lift"),
      IntervalText(ci, "habit_specific_lift"));
  std::string above;
  if (At(ci, "win_rate_above_half").is_boolean()) {
    above = At(ci, "win_rate_above_half").get<bool>() ? "  above 1/2" : "  not above 1/2";
  }
  row("win rate (correct vs wrong prior)", r["win_rate"], At(s, "win_rate"), IntervalText(ci, "win_rate") + above);
  row("top1: physics only", At(r, "top1", "physics_only"), At(s, "top1", "physics_only"));
  row("top1: correct habit", At(r, "top1", "correct_habit"), At(s, "top1", "correct_habit"));
  row("effective chance 1/|F + truth|", r["effective_chance"], At(s, "effective_chance"), "the top1 baseline");
  row("top1 chance 1/M", At(r, "top1", "chance"), At(s, "top1", "chance"));
  row("true past feasible (chi2)", r["gt_feasible"], At(s, "gt_feasible"));
  row("physics calibration (test set in F)", At(r, "physics_calibration"), At(s, "physics_calibration"));
  row("operator id top1 (per episode)", r["operator_id_top1"], At(s, "operator_id_top1"),
      IntervalText(ci, "operator_id_top1") + "  chance 1/K " + Figure(r["operator_id_chance"]));
  if (r.contains("neighbours_fill")) {
    row("neighbours slots filled (a state reaching z')", r["neighbours_fill"], At(s, "neighbours_fill"),
        "mean set size " + Figure(r["mean_candidates"], "%.1f"));
  }
  format = "%.1f";
  row("solver failures per seed (feasible, map)", r["solver_failures"], At(s, "solver_failures"));
  if (r.contains("by_generator")) {
    std::fprintf(out, "  each generator alone (its candidates and the truth):\n");
    std::fprintf(out, "    %-16s %8s %8s %8s %8s %8s\n", "generator", "lift", "specific", "win rate", "eff.ch.",
                 "phys mass");
    for (const auto& generator : config["generators"]) {
      const std::string name = generator.get<std::string>();
      if (!r["by_generator"].contains(name)) continue;
      const nlohmann::json& g = r["by_generator"][name];
      const nlohmann::json& gs = At(s, "by_generator", name.c_str());
      std::fprintf(out, "    %-16s %8s %8s %8s %8s %8s   (lift std %s)\n", name.c_str(), Figure(g["mass_lift"], "%+.3f").c_str(),
                   Figure(g["habit_specific_lift"], "%+.3f").c_str(), Figure(g["win_rate"]).c_str(),
                   Figure(g["effective_chance"]).c_str(), Figure(At(g, "mass_gt", "physics_only")).c_str(),
                   Figure(At(gs, "mass_lift")).c_str());
    }
  }
}

void PrintReportWarnings(const nlohmann::json& report) {
  if (!report.contains("warnings")) return;
  for (const nlohmann::json& w : report["warnings"]) {
    std::fprintf(stderr, "hpn %s: warning: %s\n", CurrentCommand().c_str(), w.get<std::string>().c_str());
  }
}

}  // namespace hpn::cli
