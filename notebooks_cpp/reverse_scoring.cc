// %% [markdown]
// # Reverse scoring: which past led to the observed state?
//
// docs/method.md §2. For a test transition (z*, a*) -> z', M = 32
// candidate pasts (the truth in a hidden slot; the others from the `dataset`, `shuffled`
// and `feasible` generators) are scored by l_phys alone, or by l_phys + l_hab under the
// correct operator's prior, a wrong operator's, or the pooled prior. The feasible pasts
// sit at z* + r .* N(0, I) with r_i = s * median |z'_i - z_i|: the ambiguity scale s sets
// how close they are, and so how much any action prior centred near the truth helps.
// This notebook sweeps s, and scores `neighbours` (real states of other episodes that
// reach z', no radius) in place of `feasible`. Every figure is a mean +/- std over three
// *pipeline* seeds: each seed draws its own world, split and models.
//
// Run: `reverse_scoring [--seed S] [--quick] [--out DIR]` (pipeline seeds S, S+1, S+2).

// %%
#include <algorithm>
#include <cmath>

#include "hpn/studies/reverse_scoring_study.h"
#include "hpn/studies/outcomes.h"
#include "notebook.h"

namespace {

using hpn::notebook::Format;
using hpn::notebook::FormatInterval;
using hpn::notebook::FormatMeanStd;

const nlohmann::json& Std(const nlohmann::json& report, const std::string& key, const std::string& sub = "") {
  static const nlohmann::json kNull;
  const nlohmann::json& s = report["std"];
  if (!s.is_object() || !s.contains(key)) return kNull;
  if (sub.empty()) return s[key];
  return s[key].is_object() && s[key].contains(sub) ? s[key][sub] : kNull;
}

}  // namespace

HPN_NOTEBOOK("reverse_scoring",
             "# Reverse scoring\n\nPosterior mass on the true past among M = 32 candidates under each prior, and how "
             "it moves with the ambiguity of the candidates (docs/method.md §2); mean +/- std over "
             "three pipeline seeds (world, split, models and candidates redrawn per seed).") {

  // %% [markdown]
  // ## 1. Three pipelines, each scored at five ambiguity scales and with neighbours

  // %%
  hpn::studies::AmbiguitySweepOptions options;
  options.study.world = nb.world_options();
  options.study.seeds = {nb.seed(), nb.seed() + 1, nb.seed() + 2};
  options.study.scoring.num_trials = nb.quick() ? 200 : 1000;
  const nlohmann::json sweep = hpn::studies::RunAmbiguitySweep(options, nb.context());
  nb.Record(sweep);
  const nlohmann::json& main = sweep["sweep"]["1"];  // the default scale

  // %% [markdown]
  // ## 2. At the default scale (s = 1)

  // %%
  const std::vector<std::string> priors = {"physics_only", "correct_habit", "wrong_habit", "pooled_habit"};
  std::vector<std::vector<std::string>> rows;
  std::vector<double> means, stds;
  for (const std::string& prior : priors) {
    means.push_back(main["mass_gt"][prior].is_number() ? main["mass_gt"][prior].get<double>() : std::nan(""));
    stds.push_back(Std(main, "mass_gt", prior).is_number() ? Std(main, "mass_gt", prior).get<double>() : 0.0);
    rows.push_back({prior, FormatMeanStd(main["mass_gt"][prior], Std(main, "mass_gt", prior)),
                    FormatMeanStd(main["top1"][prior], Std(main, "top1", prior))});
  }
  nb.Table({"prior", "mass on the true past", "top1"}, rows);
  const nlohmann::json& ci = main["intervals"];
  nb.Table({"readout", "mean +/- std (3 pipelines)", "95% interval", "baseline"},
           {{"mass lift (correct - physics only)", FormatMeanStd(main["mass_lift"], Std(main, "mass_lift")),
             FormatInterval(ci["mass_lift"]), "0"},
            {"habit-specific lift (correct - pooled)",
             FormatMeanStd(main["habit_specific_lift"], Std(main, "habit_specific_lift")),
             FormatInterval(ci["habit_specific_lift"]), "0"},
            {"win rate (correct vs each wrong prior)", FormatMeanStd(main["win_rate"], Std(main, "win_rate")),
             FormatInterval(ci["win_rate"]), "0.5 (paper, DROID: 0.649 +/- 0.015)"},
            {"top1 under the correct habit", FormatMeanStd(main["top1"]["correct_habit"], Std(main, "top1", "correct_habit")),
             "", "effective chance " + FormatMeanStd(main["effective_chance"], Std(main, "effective_chance")) +
                     " (1/M = " + Format(main["top1"]["chance"].get<double>()) + ")"},
            {"operator id top1 (per episode)", FormatMeanStd(main["operator_id_top1"], Std(main, "operator_id_top1")),
             FormatInterval(ci["operator_id_top1"]), "1/K = " + Format(main["operator_id_chance"].get<double>())},
            {"true past feasible", FormatMeanStd(main["gt_feasible"], Std(main, "gt_feasible")), "", "F's coverage 0.99"},
            {"physics calibration", FormatMeanStd(main["physics_calibration"], Std(main, "physics_calibration")), "",
             "warn below 0.9"}});
  nb.BarPlot("mass.svg", "Posterior mass on the true past per prior, s = 1 (mean +/- std over pipelines)", "mass",
             {"physics only", "correct habit", "wrong habit", "pooled habit"}, means, stds);

  // %% [markdown]
  // Each generator alone (its candidates and the truth, renormalised): which candidates
  // carry the lift.

  // %%
  std::vector<std::vector<std::string>> by_rows;
  for (const auto& [name, g] : main["by_generator"].items()) {
    const nlohmann::json& gs = main["std"]["by_generator"][name];
    by_rows.push_back({name, FormatMeanStd(g["mass_lift"], gs["mass_lift"]),
                       FormatMeanStd(g["habit_specific_lift"], gs["habit_specific_lift"]),
                       FormatMeanStd(g["win_rate"], gs["win_rate"]), FormatMeanStd(g["effective_chance"], gs["effective_chance"]),
                       FormatMeanStd(g["mass_gt"]["physics_only"], gs["mass_gt"]["physics_only"])});
  }
  nb.Table({"generator", "lift", "habit-specific lift", "win rate", "effective chance", "mass, physics only"}, by_rows);
  const nlohmann::json& matrix = main["win_matrix"];
  Eigen::MatrixXd win_matrix(matrix.size(), matrix.size());
  for (size_t r = 0; r < matrix.size(); ++r) {
    for (size_t c = 0; c < matrix[r].size(); ++c) {
      win_matrix(r, c) = matrix[r][c].is_number() ? matrix[r][c].get<double>() : std::nan("");
    }
  }
  nb.HeatMap("win_matrix.svg", "Win rate of the true operator's prior (row) over prior k (column), s = 1", "prior k",
             "true operator", win_matrix);

  // %% [markdown]
  // ## 3. The readouts against the ambiguity scale

  // %%
  const std::vector<std::pair<std::string, std::string>> readouts = {
      {"mass_gt.physics_only", "mass, physics only"}, {"mass_gt.correct_habit", "mass, correct habit"},
      {"mass_gt.wrong_habit", "mass, wrong habit"},   {"mass_gt.pooled_habit", "mass, pooled habit"},
      {"mass_lift", "lift"},                          {"habit_specific_lift", "habit-specific lift"},
      {"win_rate", "win rate"}};
  const auto figure = [](const nlohmann::json& report, const std::string& key, bool spread) -> double {
    const nlohmann::json& root = spread ? report["std"] : report;
    const size_t dot = key.find('.');
    const nlohmann::json& v = dot == std::string::npos ? root[key] : root[key.substr(0, dot)][key.substr(dot + 1)];
    return v.is_number() ? v.get<double>() : (spread ? 0.0 : std::nan(""));
  };
  std::vector<hpn::notebook::Series> series;
  std::vector<std::vector<std::string>> sweep_rows;
  for (const auto& [key, label] : readouts) series.push_back({label, {}, {}, {}});
  for (double s : options.scales) {
    const nlohmann::json& r = sweep["sweep"][hpn::studies::FormatScale(s)];
    std::vector<std::string> row = {Format(s), Format(r["config"]["ambiguity_radius"][0].get<double>(), 2)};
    for (size_t k = 0; k < readouts.size(); ++k) {
      series[k].x.push_back(s);
      series[k].y.push_back(figure(r, readouts[k].first, false));
      series[k].err.push_back(figure(r, readouts[k].first, true));
      row.push_back(FormatMeanStd(series[k].y.back(), series[k].err.back()));
    }
    row.push_back(Format(r["effective_chance"].get<double>()));
    row.push_back(Format(r["solver_failures"].get<double>(), 4));
    sweep_rows.push_back(row);
  }
  const nlohmann::json& nbrs = sweep["neighbours"];
  std::vector<std::string> nrow = {"neighbours", "-"};
  for (const auto& [key, label] : readouts) {
    nrow.push_back(FormatMeanStd(figure(nbrs, key, false), figure(nbrs, key, true)));
  }
  nrow.push_back(Format(nbrs["effective_chance"].get<double>()));
  nrow.push_back(Format(nbrs["solver_failures"].get<double>(), 4));
  sweep_rows.push_back(nrow);
  std::vector<std::string> header = {"s", "r_0 (rad, mean over pipelines)"};
  for (const auto& [key, label] : readouts) header.push_back(label);
  header.push_back("effective chance");
  header.push_back("solver failures per seed (kept)");
  nb.Table(header, sweep_rows);
  nb.LinePlot("ambiguity_sweep.svg",
              "Readouts against the ambiguity scale s (feasible pasts s steps of motion from the truth)",
              "ambiguity scale s", "mass / lift / win rate", series, /*log_x=*/true);
  nb.Markdown("Neighbours (real states of other episodes that reach z', " +
              Format(100 * nbrs["neighbours_fill"].get<double>(), 2) + "% of its slots filled, mean set size " +
              Format(nbrs["mean_candidates"].get<double>(), 3) + "): lift " +
              FormatMeanStd(nbrs["mass_lift"], Std(nbrs, "mass_lift")) + ", habit-specific lift " +
              FormatMeanStd(nbrs["habit_specific_lift"], Std(nbrs, "habit_specific_lift")) + ", win rate " +
              FormatMeanStd(nbrs["win_rate"], Std(nbrs, "win_rate")) + ".");

  // %% [markdown]
  // ## 4. What depends on the radius

  // %%
  const auto span = [&](size_t k) {
    const auto [lo, hi] = std::minmax_element(series[k].y.begin(), series[k].y.end());
    return std::pair{*lo, *hi};
  };
  const auto [lift_lo, lift_hi] = span(4);
  const auto [win_lo, win_hi] = span(6);
  const auto [specific_lo, specific_hi] = span(5);
  const double lift_range = lift_hi - lift_lo, win_range = win_hi - win_lo;
  const nlohmann::json& main_ci = main["intervals"];
  const bool win_above_half = main_ci["win_rate_above_half"].is_boolean() && main_ci["win_rate_above_half"].get<bool>();
  const bool specific_above_zero =
      main_ci["habit_specific_lift"].is_array() && main_ci["habit_specific_lift"][0].get<double>() > 0.0;
  const std::string level = hpn::studies::ReverseScoringOutcome(nb.json()).level;
  nb.json()["outcome"] = {{"level", level},
                          {"win_rate_above_half", win_above_half},
                          {"habit_specific_lift_above_zero", specific_above_zero},
                          {"lift_range", lift_range},
                          {"win_rate_range", win_range},
                          {"lift_moves_more_than_win_rate", lift_range > win_range}};
  // The figures at the smallest, the default and the largest scale, for the prose.
  const size_t last = options.scales.size() - 1;
  const auto at = [&](size_t k, size_t i) { return Format(series[k].y[i], 2); };
  nb.Markdown(
      "**Outcome (" + level + ": the win rate at s = 1 " + (win_above_half ? "above" : "not above") +
      " 1/2 and the habit-specific lift's interval " + (specific_above_zero ? "above" : "not above") +
      " 0).** Over s = " + Format(options.scales.front()) + " to " + Format(options.scales.back()) +
      " the mass lift runs from " + Format(lift_lo, 2) + " to " + Format(lift_hi, 2) + " (a range of " +
      Format(lift_range, 2) + "), the habit-specific lift from " + Format(specific_lo, 2) + " to " +
      Format(specific_hi, 2) + " and the win rate from " + Format(win_lo, 3) + " to " + Format(win_hi, 3) +
      ". Physics alone hardly tells the candidates apart at any scale (physics-only mass " + at(0, 0) + " at s = " +
      Format(options.scales.front()) + ", " + at(0, last) + " at s = " + Format(options.scales.back()) +
      "): the feasible pasts are built to reach z'. What moves is the action they need. Close to the truth it is "
      "nearly the true action, so no prior separates them and the lift is small. Farther away it is further off, "
      "and every action prior puts its mass on the truth -- the wrong habit reaches " + at(2, last) +
      " and the pooled one " + at(3, last) + " at s = " + Format(options.scales.back()) +
      ", so the lift grows while the habit-specific lift and the win rate fall back (" + at(5, last) + ", " +
      Format(series[6].y[last], 3) +
      "): the alternatives are then implausible to every operator, and knowing which operator acted adds little. "
      "So the lift is a property of the candidate set, and the operator-specific readouts (the win rate, the "
      "habit-specific lift, the operator identification) depend on the scale too, peaking in between; a figure "
      "is comparable only with the scale it was measured at. At s = 1 the correct prior beats a wrong one in " +
      Format(100 * main["win_rate"].get<double>(), 3) + "% of pairs (" + FormatInterval(main_ci["win_rate"]) +
      (win_above_half ? ", above 1/2" : ", not above 1/2") +
      "); the paper's DROID win rate is 0.649 +/- 0.015, with DROID's own candidates.");
}
