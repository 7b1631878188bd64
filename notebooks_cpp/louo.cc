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
  nlohmann::json report = hpn::studies::LouoOverSeeds(w.data, options, {nb.seed(), nb.seed() + 1, nb.seed() + 2},
                                                      nb.context());
  report["config"]["world"] = w.config;
  nb.Record(report);
  const nlohmann::json aggregate = {{"mean", nb.json()}, {"std", nb.json()["std"]}};

  // %% [markdown]
  // ## 2. Per operator, the summary, and what it says

  // %%
  std::vector<std::vector<std::string>> rows;
  const nlohmann::json& per = aggregate["mean"]["operators"];
  for (const nlohmann::json& o : per) {
    rows.push_back({std::to_string(static_cast<int>(o["operator"].get<double>())),
                    hpn::notebook::Format(o["mse_self"].get<double>()), hpn::notebook::Format(o["ratio_pooled_others"].get<double>()),
                    hpn::notebook::Format(o["ratio_single_other"].get<double>())});
  }
  nb.Table({"operator", "MSE self", "pooled others / self", "single other / self"}, rows);
  const double others = nb.json()["ratios"]["pooled_others"].get<double>();
  const double single = nb.json()["ratios"]["single_other"].get<double>();
  nb.BarPlot("ratios.svg", "MSE / MSE_self on the held-out operator (mean +/- std over seeds)", "MSE / MSE_self",
             {"pooled others", "single other", "self"}, {others, single, 1.0},
             {aggregate["std"]["ratios"]["pooled_others"].get<double>(), aggregate["std"]["ratios"]["single_other"].get<double>(), 0.0},
             true);
  nb.json()["outcome"] = {{"pooled_others_below_self", others < 1.0}, {"single_other_above_self", single > 1.0}};
  const hpn::studies::Outcome outcome = hpn::studies::LouoOutcome(nb.json());
  nb.json()["outcome"]["level"] = outcome.level;
  nb.Markdown("**Outcome (" + outcome.level + ").** " + outcome.reason + " (paper 0.38x and ~3.9x)" +
              (outcome.level == "strong" ? ": other operators' pooled data transfers (the physics is shared), while one "
                                           "other operator's data, covering other states, does not replace the operator's own."
                                         : "."));
}
