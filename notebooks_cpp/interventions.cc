// %% [markdown]
// # Interventions: does the physics f use the action?
//
// docs/method.md §3. For the physics f trained on arm7, MSE_true = mean |f(z, a) - z'|^2 on the
// test episodes; each intervention replaces the action at fixed z and reports
// MSE_x / MSE_true: `shuffle` (a permutation of the test actions), `mix` (the mean over
// 8 other actions), `swap_user` (another operator's action on the same task and phase at
// the nearest matched state) and `zero` (a = 0). Large ratios say f depends on a; the
// paper's reference points are shuffle ~10x (Kernel), ~13x (DROID), ~1352x (RH20T) and
// swap_user about equal to shuffle.
//
// Run: `interventions [--seed S] [--quick] [--out DIR]`.

// %%
#include <algorithm>
#include <cmath>

#include "hpn/studies/readout_studies.h"
#include "hpn/studies/outcomes.h"
#include "notebook.h"

HPN_NOTEBOOK("interventions",
             "# Interventions: does the physics f use the action?\n\n"
             "MSE of f with the recorded action against MSE with a replaced action, at fixed z, on the "
             "test episodes (docs/method.md §3). Ratios are the mean +/- std over intervention seeds 0, 1, 2.") {

  // %% [markdown]
  // ## 1. World and physics

  // %%
  const hpn::studies::StudyWorld w = hpn::studies::MakeStudyWorld(nb.world_options(), nb.seed(), {});
  const hpn::TransitionTable test = w.split.test.Flatten();

  // %% [markdown]
  // ## 2. The four interventions over seeds 0, 1, 2

  // %%
  hpn::studies::InterventionsStudy study =
      hpn::studies::InterventionsOverSeeds(*w.f, test, {}, {0, 1, 2}, nb.context());
  study.report["config"]["world"] = w.config;
  nb.Record(study.report);
  const hpn::inference::InterventionReport& first = *study.first;
  using By = hpn::inference::InterventionFigures::ByIntervention;

  // %% [markdown]
  // ## 3. Table, figure and what they say

  // %%
  const std::vector<std::pair<std::string, double By::*>> names = {
      {"shuffle", &By::shuffle}, {"mix", &By::mix}, {"swap_user", &By::swap_user}, {"zero", &By::zero}};
  const std::vector<std::string> paper = {"~10x Kernel, ~13x DROID, ~1352x RH20T", "~10.4x Kernel",
                                          "~1362x RH20T, about shuffle", "1.41e-4 vs 2.09e-7 (RH20T)"};
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> labels;
  std::vector<double> means, stds;
  for (size_t i = 0; i < names.size(); ++i) {
    const auto x = names[i].second;
    const hpn::MeanAndStd r = study.Summary([x](const hpn::inference::InterventionFigures& f) { return f.ratios.*x; });
    labels.push_back(names[i].first);
    means.push_back(r.mean);
    stds.push_back(r.std);
    rows.push_back({"`" + names[i].first + "`", hpn::notebook::FormatMeanStd(means.back(), stds.back()), paper[i]});
  }
  nb.Markdown("MSE_true = " + hpn::notebook::Format(study.Mean(&hpn::inference::InterventionFigures::mse_true)) +
              " on " + std::to_string(test.size()) + " test transitions.");
  nb.Table({"intervention", "MSE_x / MSE_true", "paper"}, rows);
  nb.BarPlot("ratios.svg", "Intervention ratios (log scale, mean +/- std over seeds)", "MSE_x / MSE_true", labels,
             means, stds, true);
  std::vector<std::vector<double>> items;
  for (size_t k = 0; k < first.shuffle.items.size(); ++k) {
    items.push_back({static_cast<double>(first.shuffle.items[k]), first.shuffle.errors_true[k],
                     first.shuffle.errors_intervened[k], first.zero.errors_intervened[k]});
  }
  nb.Csv("items_seed0.csv", {"item", "error_true", "error_shuffle", "error_zero"}, items);

  const double swap_vs_shuffle = means[2] / means[0];
  nb.json()["outcome"] = {{"swap_user_over_shuffle", swap_vs_shuffle}};
  const hpn::studies::Outcome shuffle = hpn::studies::ShuffleRatioOutcome(means[0]);
  const hpn::studies::Outcome swap = hpn::studies::SwapUserOutcome(swap_vs_shuffle);
  nb.json()["outcome"]["level"] = shuffle.level;
  nb.json()["outcome"]["swap_user_level"] = swap.level;
  std::string outcome = "**Outcome (shuffle " + shuffle.level + ", swap_user " + swap.level + ").** " + shuffle.reason +
                        " The weakest intervention raises it " + hpn::notebook::Format(*std::min_element(means.begin(), means.end()), 2) +
                        "x. " + swap.reason;
  if (swap.level != "strong") {
    outcome += " On arm7 another operator on the same task and phase heads for the same waypoint, so its action is "
               "nearer the truth than a random one: a property of the world, reported as it is.";
  }
  nb.Markdown(outcome);
}
