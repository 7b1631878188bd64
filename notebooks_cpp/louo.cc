// %% [markdown]
// # Leave one operator out: does the physics transfer across operators?
//
// docs/method.md §3. For each operator k, f is trained (i) on half of k's own episodes, (ii) on
// every other operator's episodes, (iii) on a single other operator's, and tested on k's
// other half. If the physics is shared, pooled others beat k's own small set (paper 0.38x)
// and a single other operator, with as little data as k, does worse (paper ~3.9x).
//
// Run: `louo [--seed S] [--quick] [--out DIR]`.

// %%
#include "hpn/studies/readout_studies.h"
#include "hpn/studies/outcomes.h"
#include "notebook.h"

HPN_NOTEBOOK("louo",
             "# Leave one operator out\n\nMSE on operator k's held-out half of f trained on all other operators "
             "and of f trained on one other operator, over MSE of f trained on k's own other half (docs/method.md §3); "
             "mean +/- std over seeds 0, 1, 2 of the halves and the weights.") {

  // %% [markdown]
  // ## 1. World and the three fits per operator, over seeds

  // %%
  const hpn::studies::StudyWorld w = hpn::studies::MakeStudyWorld(nb.world_options(), nb.seed(), {false});
  hpn::models::LouoOptions options;
  options.training.train.epochs = 40;  // the smallest fits (half an operator) need them
  hpn::studies::SeededRuns<hpn::models::LouoFigures> study =
      hpn::studies::LouoOverSeeds(w.data, options, {nb.seed(), nb.seed() + 1, nb.seed() + 2}, nb.context());
  study.report["config"]["world"] = w.config;
  nb.Record(study.report);
  using Operator = hpn::models::LouoFigures::Operator;

  // %% [markdown]
  // ## 2. Per operator, the summary, and what it says

  // %%
  std::vector<std::vector<std::string>> rows;
  const std::vector<Operator>& held_out = study.runs.front().operators;  // the same operators every seed
  for (size_t i = 0; i < held_out.size(); ++i) {
    const auto mean = [&](double Operator::*figure) {
      return study.Mean([&](const hpn::models::LouoFigures& r) { return r.operators[i].*figure; });
    };
    rows.push_back({std::to_string(held_out[i].operator_id), hpn::notebook::Format(mean(&Operator::mse_self)),
                    hpn::notebook::Format(mean(&Operator::ratio_pooled_others)),
                    hpn::notebook::Format(mean(&Operator::ratio_single_other))});
  }
  nb.Table({"operator", "MSE self", "pooled others / self", "single other / self"}, rows);
  const hpn::MeanAndStd others = study.Summary(&hpn::models::LouoFigures::ratio_pooled_others);
  const hpn::MeanAndStd single = study.Summary(&hpn::models::LouoFigures::ratio_single_other);
  nb.BarPlot("ratios.svg", "MSE / MSE_self on the held-out operator (mean +/- std over seeds)", "MSE / MSE_self",
             {"pooled others", "single other", "self"}, {others.mean, single.mean, 1.0}, {others.std, single.std, 0.0},
             true);
  const hpn::studies::LouoOutcomeFigures figures{others.mean, single.mean};
  nb.json()["outcome"] = {{"pooled_others_below_self", figures.pooled_others_below_self()},
                          {"single_other_above_self", figures.single_other_above_self()}};
  const hpn::studies::Outcome outcome = hpn::studies::LouoOutcome(figures);
  nb.json()["outcome"]["level"] = outcome.level;
  nb.Markdown("**Outcome (" + outcome.level + ").** " + outcome.reason + " (paper 0.38x and ~3.9x)" +
              (outcome.level == "strong" ? ": other operators' pooled data transfers (the physics is shared), while one "
                                           "other operator's data, covering other states, does not replace the operator's own."
                                         : "."));
}
