// %% [markdown]
// # Multistep: the action's weight over a horizon
//
// docs/method.md §3. From z_t of a test episode, the physics f is unrolled H steps with the
// episode's own actions and with another window's action sequence; the ratio of the
// errors at the horizon, shuffled / true, is reported for H in {1, 5, 10}. The paper sees
// it grow with H (1.9 / 7.3 / 13.7): a wrong action sequence drifts further with every step.
//
// Run: `multistep [--seed S] [--quick] [--out DIR]`.

// %%
#include <map>
#include <string>

#include "hpn/inference/multistep.h"
#include "hpn/report.h"
#include "hpn/studies/readout_studies.h"
#include "hpn/studies/outcomes.h"
#include "notebook.h"

HPN_NOTEBOOK("multistep",
             "# Multistep: the action's weight over a horizon\n\n"
             "f unrolled H steps on the test episodes with the true action sequence and with another window's "
             "(docs/method.md §3); mean +/- std over window seeds 0, 1, 2.") {

  // %% [markdown]
  // ## 1. World, physics, and the unrolled errors

  // %%
  const hpn::studies::StudyWorld w = hpn::studies::MakeStudyWorld(nb.world_options(), nb.seed(), {});
  const std::vector<int> horizons = {1, 5, 10};
  hpn::studies::SeededRuns<hpn::inference::MultistepFigures> study =
      hpn::studies::MultistepOverSeeds(*w.f, w.split.test, {horizons, 2000, 0}, {0, 1, 2}, nb.context());
  study.report["config"]["world"] = w.config;
  nb.Record(study.report);
  using Table = std::map<std::string, double> hpn::inference::MultistepFigures::*;
  // A figure at horizon h: its mean and std over the seeds.
  const auto at = [&study](Table table, const std::string& h) {
    return study.Summary([=](const hpn::inference::MultistepFigures& r) { return (r.*table).at(h); });
  };

  // %% [markdown]
  // ## 2. Table, figure and what they say

  // %%
  const std::vector<std::string> paper = {"1.9", "7.3", "13.7"};
  std::vector<std::vector<std::string>> rows;
  hpn::notebook::Series ratio{"shuffled / true", {}, {}, {}}, error_true{"true actions", {}, {}, {}},
      error_shuffled{"shuffled actions", {}, {}, {}};
  for (size_t i = 0; i < horizons.size(); ++i) {
    const std::string h = std::to_string(horizons[i]);
    const hpn::MeanAndStd r = at(&hpn::inference::MultistepFigures::ratios, h);
    const hpn::MeanAndStd e_true = at(&hpn::inference::MultistepFigures::mse_true, h);
    const hpn::MeanAndStd e_shuffled = at(&hpn::inference::MultistepFigures::mse_shuffled, h);
    rows.push_back({h, hpn::notebook::Format(e_true.mean), hpn::notebook::Format(e_shuffled.mean),
                    hpn::notebook::FormatMeanStd(r.mean, r.std), paper[i]});
    ratio.x.push_back(horizons[i]);
    ratio.y.push_back(r.mean);
    ratio.err.push_back(r.std);
    for (auto* s : {&error_true, &error_shuffled}) s->x.push_back(horizons[i]);
    error_true.y.push_back(e_true.mean);
    error_true.err.push_back(e_true.std);
    error_shuffled.y.push_back(e_shuffled.mean);
    error_shuffled.err.push_back(e_shuffled.std);
  }
  nb.Table({"H", "MSE true", "MSE shuffled", "ratio", "paper"}, rows);
  nb.LinePlot("ratios.svg", "Multistep ratio over the horizon", "horizon H (steps)", "MSE shuffled / MSE true", {ratio},
              false, true);
  nb.LinePlot("errors.svg", "Error at the horizon", "horizon H (steps)", "mean |z_hat - z|^2", {error_true, error_shuffled},
              false, true);
  const hpn::studies::MultistepOutcomeFigures figures = hpn::studies::ReadMultistep(study);
  const bool grows = figures.grows_with_horizon();
  const hpn::studies::Outcome outcome = hpn::studies::MultistepOutcome(figures);
  nb.json()["outcome"] = {{"grows_with_horizon", grows}, {"level", outcome.level}};
  nb.Markdown("**Outcome (" + outcome.level + ").** " + outcome.reason +
              (grows ? " A wrong action sequence drifts further with every step than f's own error compounds."
                     : " f's own error compounds as fast as the wrong actions drift."));
}
