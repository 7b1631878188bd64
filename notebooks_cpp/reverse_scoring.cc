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

using hpn::inference::ReverseScoringResult;
using hpn::notebook::Format;
using hpn::notebook::FormatInterval;
using hpn::notebook::FormatMeanStd;
using hpn::studies::ScoringRun;
using hpn::studies::ScoringRuns;
using Figure = double ReverseScoringResult::*;

// A figure's mean and std over the pipeline seeds (the report's top level and "std").
hpn::MeanAndStd Over(const ScoringRuns& runs, Figure figure) {
  return runs.Summary([figure](const ScoringRun& r) { return r.result.*figure; });
}
// The same of one generator's candidates alone.
hpn::MeanAndStd Over(const ScoringRuns& runs, size_t generator, Figure figure) {
  return runs.Summary([=](const ScoringRun& r) { return r.result.by_generator[generator].result.*figure; });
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
  const hpn::studies::AmbiguitySweep sweep = hpn::studies::RunAmbiguitySweep(options, nb.context());
  nb.Record(sweep.report);
  const ScoringRuns& main = sweep.at(1.0);  // the default scale

  // %% [markdown]
  // ## 2. At the default scale (s = 1)

  // %%
  struct Prior {
    const char* name;
    const char* label;
    Figure mass;
    Figure top1;
  };
  const std::vector<Prior> priors = {
      {"physics_only", "physics only", &ReverseScoringResult::mass_gt_physics_only,
       &ReverseScoringResult::top1_physics_only},
      {"correct_habit", "correct habit", &ReverseScoringResult::mass_gt_correct_habit,
       &ReverseScoringResult::top1_correct_habit},
      {"wrong_habit", "wrong habit", &ReverseScoringResult::mass_gt_wrong_habit, &ReverseScoringResult::top1_wrong_habit},
      {"pooled_habit", "pooled habit", &ReverseScoringResult::mass_gt_pooled_habit,
       &ReverseScoringResult::top1_pooled_habit}};
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> labels;
  std::vector<double> means, stds;
  for (const Prior& prior : priors) {
    const hpn::MeanAndStd mass = Over(main, prior.mass);
    labels.push_back(prior.label);
    means.push_back(mass.mean);
    stds.push_back(hpn::notebook::ErrorBar(mass));
    rows.push_back({prior.name, FormatMeanStd(mass), FormatMeanStd(Over(main, prior.top1))});
  }
  nb.Table({"prior", "mass on the true past", "top1"}, rows);
  const hpn::studies::ScoringIntervalSet& ci = main.intervals;
  const hpn::MeanAndStd identification = main.Summary(&ScoringRun::operator_id_top1);
  const double id_chance = main.Mean([](const ScoringRun& r) { return r.identification.chance; });
  nb.Table({"readout", "mean +/- std (3 pipelines)", "95% interval", "baseline"},
           {{"mass lift (correct - physics only)", FormatMeanStd(main.Summary(&ScoringRun::mass_lift)),
             FormatInterval(ci.mass_lift), "0"},
            {"habit-specific lift (correct - pooled)", FormatMeanStd(main.Summary(&ScoringRun::habit_specific_lift)),
             FormatInterval(ci.habit_specific_lift), "0"},
            {"win rate (correct vs each wrong prior)", FormatMeanStd(main.Summary(&ScoringRun::win_rate)),
             FormatInterval(ci.win_rate), "0.5 (paper, DROID: 0.649 +/- 0.015)"},
            {"top1 under the correct habit", FormatMeanStd(Over(main, &ReverseScoringResult::top1_correct_habit)), "",
             "effective chance " + FormatMeanStd(Over(main, &ReverseScoringResult::effective_chance)) +
                 " (1/M = " + Format(Over(main, &ReverseScoringResult::top1_chance).mean) + ")"},
            {"operator id top1 (per episode)", FormatMeanStd(identification), FormatInterval(ci.operator_id_top1),
             "1/K = " + Format(id_chance)},
            {"true past feasible", FormatMeanStd(Over(main, &ReverseScoringResult::gt_feasible)), "", "F's coverage 0.99"},
            {"physics calibration", FormatMeanStd(Over(main, &ReverseScoringResult::physics_calibration)), "",
             "warn below 0.9"}});
  nb.BarPlot("mass.svg", "Posterior mass on the true past per prior, s = 1 (mean +/- std over pipelines)", "mass",
             labels, means, stds);

  // %% [markdown]
  // Each generator alone (its candidates and the truth, renormalised): which candidates
  // carry the lift.

  // %%
  std::vector<std::vector<std::string>> by_rows;
  const std::vector<hpn::inference::GeneratorScoring>& generators = main.runs.front().result.by_generator;
  for (size_t g = 0; g < generators.size(); ++g) {
    by_rows.push_back({generators[g].generator, FormatMeanStd(Over(main, g, &ReverseScoringResult::mass_lift)),
                       FormatMeanStd(Over(main, g, &ReverseScoringResult::habit_specific_lift)),
                       FormatMeanStd(Over(main, g, &ReverseScoringResult::win_rate)),
                       FormatMeanStd(Over(main, g, &ReverseScoringResult::effective_chance)),
                       FormatMeanStd(Over(main, g, &ReverseScoringResult::mass_gt_physics_only))});
  }
  nb.Table({"generator", "lift", "habit-specific lift", "win rate", "effective chance", "mass, physics only"}, by_rows);
  // The win matrix's mean over the pipelines (NaN where a run has no trial of that operator).
  Eigen::MatrixXd win_matrix = Eigen::MatrixXd::Zero(main.runs.front().result.win_matrix.rows(),
                                                     main.runs.front().result.win_matrix.cols());
  for (const ScoringRun& r : main.runs) win_matrix += r.result.win_matrix / static_cast<double>(main.runs.size());
  nb.HeatMap("win_matrix.svg", "Win rate of the true operator's prior (row) over prior k (column), s = 1", "prior k",
             "true operator", win_matrix);

  // %% [markdown]
  // ## 3. The readouts against the ambiguity scale

  // %%
  const std::vector<std::pair<Figure, std::string>> readouts = {
      {&ReverseScoringResult::mass_gt_physics_only, "mass, physics only"},
      {&ReverseScoringResult::mass_gt_correct_habit, "mass, correct habit"},
      {&ReverseScoringResult::mass_gt_wrong_habit, "mass, wrong habit"},
      {&ReverseScoringResult::mass_gt_pooled_habit, "mass, pooled habit"},
      {&ReverseScoringResult::mass_lift, "lift"},
      {&ReverseScoringResult::habit_specific_lift, "habit-specific lift"},
      {&ReverseScoringResult::win_rate, "win rate"}};
  // The feasible generator's radius along the first joint, the mean over pipelines.
  const auto radius = [](const ScoringRuns& runs) {
    return runs.Mean([](const ScoringRun& r) { return r.result.ambiguity_radius(0); });
  };
  const auto solver_failures = [](const ScoringRuns& runs) {
    return runs.Mean([](const ScoringRun& r) { return static_cast<double>(r.result.solver_failures); });
  };
  std::vector<hpn::notebook::Series> series;
  std::vector<std::vector<std::string>> sweep_rows;
  for (const auto& [figure, label] : readouts) series.push_back({label, {}, {}, {}});
  for (size_t i = 0; i < sweep.scales.size(); ++i) {
    const ScoringRuns& r = sweep.sweep[i];
    std::vector<std::string> row = {Format(sweep.scales[i]), Format(radius(r), 2)};
    for (size_t k = 0; k < readouts.size(); ++k) {
      const hpn::MeanAndStd figure = Over(r, readouts[k].first);
      series[k].x.push_back(sweep.scales[i]);
      series[k].y.push_back(figure.mean);
      series[k].err.push_back(hpn::notebook::ErrorBar(figure));
      row.push_back(FormatMeanStd(series[k].y.back(), series[k].err.back()));
    }
    row.push_back(Format(Over(r, &ReverseScoringResult::effective_chance).mean));
    row.push_back(Format(solver_failures(r), 4));
    sweep_rows.push_back(row);
  }
  const ScoringRuns& nbrs = sweep.neighbours.value();
  std::vector<std::string> nrow = {"neighbours", "-"};
  for (const auto& [figure, label] : readouts) {
    const hpn::MeanAndStd f = Over(nbrs, figure);
    nrow.push_back(FormatMeanStd(f.mean, hpn::notebook::ErrorBar(f)));
  }
  nrow.push_back(Format(Over(nbrs, &ReverseScoringResult::effective_chance).mean));
  nrow.push_back(Format(solver_failures(nbrs), 4));
  sweep_rows.push_back(nrow);
  std::vector<std::string> header = {"s", "r_0 (rad, mean over pipelines)"};
  for (const auto& [figure, label] : readouts) header.push_back(label);
  header.push_back("effective chance");
  header.push_back("solver failures per seed (kept)");
  nb.Table(header, sweep_rows);
  nb.LinePlot("ambiguity_sweep.svg",
              "Readouts against the ambiguity scale s (feasible pasts s steps of motion from the truth)",
              "ambiguity scale s", "mass / lift / win rate", series, /*log_x=*/true);
  nb.Markdown("Neighbours (real states of other episodes that reach z', " +
              Format(100 * Over(nbrs, &ReverseScoringResult::neighbours_fill).mean, 2) + "% of its slots filled, mean set size " +
              Format(Over(nbrs, &ReverseScoringResult::mean_candidates).mean, 3) + "): lift " +
              FormatMeanStd(nbrs.Summary(&ScoringRun::mass_lift)) + ", habit-specific lift " +
              FormatMeanStd(nbrs.Summary(&ScoringRun::habit_specific_lift)) + ", win rate " +
              FormatMeanStd(nbrs.Summary(&ScoringRun::win_rate)) + ".");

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
  const hpn::studies::ReverseScoringChecks checks = hpn::studies::CheckReverseScoring(ci);
  const bool win_above_half = checks.win_rate_above_half;
  const bool specific_above_zero = checks.habit_specific_lift_above_zero;
  const double win_rate = main.Mean(&ScoringRun::win_rate);
  const std::string level =
      hpn::studies::ReverseScoringOutcome(win_rate, main.Mean(&ScoringRun::habit_specific_lift), ci).level;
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
      Format(100 * win_rate, 3) + "% of pairs (" + FormatInterval(ci.win_rate) +
      (win_above_half ? ", above 1/2" : ", not above 1/2") +
      "); the paper's DROID win rate is 0.649 +/- 0.015, with DROID's own candidates.");
}
