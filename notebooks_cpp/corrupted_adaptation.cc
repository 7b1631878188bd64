// %% [markdown]
// # Corrupted adaptation (ax2): does the adapted physics stay clean?
//
// docs/method.md §4. The adaptation shots record 2a instead of a. Each regime adapts on them;
// reported is the *clean-physics* error of the adapted f, |f(z, a) - z'|^2 with the true
// actions on clean held-out data. Freeze keeps f*, so its physics stays clean; finetune
// can absorb the corruption into the law. Paper: ~150x cleaner with freeze.
//
// Run: `corrupted_adaptation [--seed S] [--quick] [--out DIR]`.

// %%
#include <limits>

#include "hpn/studies/adaptation_studies.h"
#include "hpn/studies/outcomes.h"
#include "notebook.h"

HPN_NOTEBOOK("corrupted_adaptation",
             "# Corrupted adaptation (ax2)\n\nClean-physics MSE of the adapted f after adapting on shots whose actions "
             "were recorded as 2a (docs/method.md §4); mean +/- std over seeds 0, 1, 2.") {

  // %% [markdown]
  // ## 1. World, f* without operator 3, corrupted shots

  // %%
  hpn::studies::AdaptationStudyOptions options = nb.adaptation_options();
  const std::vector<int> budgets = nb.quick() ? std::vector<int>{16, 64} : std::vector<int>{16, 64, 256};
  const std::vector<hpn::models::AdaptationRegime> regimes = {hpn::models::AdaptationRegime::kFreeze,
                                                              hpn::models::AdaptationRegime::kFinetune};

  // %% [markdown]
  // ## 2. Freeze and finetune on the ax2 shots

  // %%
  const hpn::studies::LowShotStudy study =
      hpn::studies::RunLowShotStudy(options, regimes, budgets, /*corrupt_ax2=*/true, nb.context());
  nb.Record(study.report);
  std::vector<hpn::notebook::Series> curves;
  for (auto regime : regimes) {
    const std::string name = hpn::models::ToString(regime);
    hpn::notebook::Series curve{name, {}, {}, {}};
    for (int n : budgets) {
      const hpn::MeanAndStd mse = study.at(regime, n).Summary(&hpn::studies::AdaptationErrors::clean_physics_mse);
      curve.x.push_back(n);
      curve.y.push_back(mse.mean);
      curve.err.push_back(mse.std);
    }
    curves.push_back(curve);
  }

  // %% [markdown]
  // ## 3. Table, figure and what they say

  // %%
  std::vector<std::vector<std::string>> rows;
  const std::vector<double> ratios = hpn::studies::FinetuneOverFreeze(study);
  for (size_t i = 0; i < budgets.size(); ++i) {
    nb.json()["ratio_finetune_over_freeze"][std::to_string(budgets[i])] = ratios[i];
    rows.push_back({std::to_string(budgets[i]), hpn::notebook::FormatMeanStd(curves[0].y[i], curves[0].err[i]),
                    hpn::notebook::FormatMeanStd(curves[1].y[i], curves[1].err[i]), hpn::notebook::Format(ratios[i], 3) + "x"});
  }
  nb.Table({"N", "freeze", "finetune", "finetune / freeze"}, rows);
  nb.LinePlot("clean_physics_mse.svg", "Clean-physics MSE after ax2 adaptation", "shots N", "clean-physics MSE", curves,
              true, true);
  const hpn::studies::CorruptedAdaptationFigures figures = hpn::studies::ReadCorruptedAdaptation(study);
  const double smallest_ratio = figures.smallest_ratio;
  const std::string level = hpn::studies::CorruptedAdaptationOutcome(figures).level;
  nb.json()["outcome"] = hpn::internal::FieldsToJson(figures);
  nb.json()["outcome"]["level"] = level;
  nb.Markdown("**Outcome (" + level +
              ").** Freeze's physics stays clean: finetune's clean-physics error is at least " +
              hpn::notebook::Format(smallest_ratio, 3) + "x freeze's at every budget (paper ~150x).");
}
