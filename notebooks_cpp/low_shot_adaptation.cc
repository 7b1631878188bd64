// %% [markdown]
// # Low-shot adaptation: freeze, finetune, scratch
//
// docs/method.md §4. The physics f* is trained without operator K = 3; K's episodes are split
// in half, N shots are drawn from one half and the other half is held out. The three
// regimes fit the thin interface g: [z; u] -> a (and, except under freeze, f) on the
// shots; reported is the held-out next-state MSE |f(z, g(z, u)) - z'|^2 over budgets N and
// seeds 0, 1, 2. Paper: freeze <= scratch at low N, about finetune.
//
// Run: `low_shot_adaptation [--seed S] [--quick] [--out DIR]`.

// %%
#include "hpn/studies/adaptation_studies.h"
#include "hpn/studies/outcomes.h"
#include "notebook.h"

HPN_NOTEBOOK("low_shot_adaptation",
             "# Low-shot adaptation\n\nHeld-out next-state MSE of operator 3 after adapting on N shots, per regime "
             "(docs/method.md §4); mean +/- std over seeds 0, 1, 2 (the shots, the halves and g's weights).") {

  // %% [markdown]
  // ## 1. World and f* without operator 3

  // %%
  hpn::studies::AdaptationStudyOptions options = nb.adaptation_options();
  const std::vector<int> budgets = nb.quick() ? std::vector<int>{5, 16, 64} : std::vector<int>{5, 16, 32, 64, 128, 256};
  const std::vector<hpn::models::AdaptationRegime> regimes = {
      hpn::models::AdaptationRegime::kFreeze, hpn::models::AdaptationRegime::kFinetune,
      hpn::models::AdaptationRegime::kScratch};

  // %% [markdown]
  // ## 2. Every regime at every budget, over three seeds

  // %%
  const hpn::studies::LowShotStudy study =
      hpn::studies::RunLowShotStudy(options, regimes, budgets, /*corrupt_ax2=*/false, nb.context());
  nb.Record(study.report);
  std::vector<hpn::notebook::Series> curves;
  std::vector<std::vector<double>> csv;
  for (auto regime : regimes) {
    const std::string name = hpn::models::ToString(regime);
    hpn::notebook::Series curve{name, {}, {}, {}};
    for (int n : budgets) {
      const hpn::MeanAndStd mse = study.at(regime, n).Summary(&hpn::studies::AdaptationErrors::heldout_mse);
      curve.x.push_back(n);
      curve.y.push_back(mse.mean);
      curve.err.push_back(mse.std);
      csv.push_back({static_cast<double>(regime == hpn::models::AdaptationRegime::kFreeze     ? 0
                                         : regime == hpn::models::AdaptationRegime::kFinetune ? 1
                                                                                               : 2),
                     static_cast<double>(n), curve.y.back(), curve.err.back()});
    }
    curves.push_back(curve);
  }

  // %% [markdown]
  // ## 3. Table, figure and what they say

  // %%
  std::vector<std::vector<std::string>> rows;
  for (size_t i = 0; i < budgets.size(); ++i) {
    rows.push_back({std::to_string(budgets[i]), hpn::notebook::FormatMeanStd(curves[0].y[i], curves[0].err[i]),
                    hpn::notebook::FormatMeanStd(curves[1].y[i], curves[1].err[i]),
                    hpn::notebook::FormatMeanStd(curves[2].y[i], curves[2].err[i])});
  }
  nb.Table({"N", "freeze", "finetune", "scratch"}, rows);
  nb.LinePlot("heldout_mse.svg", "Held-out next-state MSE over the shot budget", "shots N", "held-out MSE", curves, true,
              true);
  nb.Csv("heldout_mse.csv", {"regime (0 freeze, 1 finetune, 2 scratch)", "N", "mean", "std"}, csv);
  const hpn::studies::LowShotFigures figures = hpn::studies::ReadLowShot(study);
  const std::string level = hpn::studies::LowShotOutcome(figures).level;
  nb.json()["outcome"] = hpn::internal::FieldsToJson(figures);
  nb.json()["outcome"]["level"] = level;
  const double gain_low = figures.freeze_gain_at_lowest_n;
  const bool freeze_wins_low = figures.freeze_at_most_scratch_low_n, freeze_wins_high = figures.freeze_at_most_scratch_high_n;
  nb.Markdown("**Outcome (" + level +
              ").** At N = " + std::to_string(budgets[0]) + " scratch's error is " + hpn::notebook::Format(gain_low, 2) +
              "x freeze's" + (freeze_wins_low ? ", as the paper reports" : ", against the paper") + ". At N = " +
              std::to_string(budgets.back()) + (freeze_wins_high ? " freeze still leads." :
              " scratch and finetune overtake freeze: with enough shots a free f also absorbs the operator's habit, "
              "which lowers the held-out error of this operator but no longer separates habit from physics (see "
              "corrupted_adaptation)."));
}
