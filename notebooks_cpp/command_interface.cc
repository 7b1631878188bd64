// %% [markdown]
// # The command interface: oracle, mid, coarse
//
// docs/method.md §4. The thin interface g: [z; u] -> a sees the operator's command u at three
// levels of lossiness: `oracle` (the waypoint), `mid` (a noisy, quantised waypoint) and
// `coarse` (the task id only). With f* frozen (trained without operator 3), g is fitted
// on N = 64 shots of operator 3 at each level; the held-out MSE |f*(z, g(z, u)) - z'|^2
// is compared with f* given the true actions. A too-coarse u makes freeze + g look bad
// although f* itself is accurate: that diagnoses the interface, not the physics.
//
// Run: `command_interface [--seed S] [--quick] [--out DIR]`.

// %%
#include "hpn/studies/adaptation_studies.h"
#include "hpn/studies/outcomes.h"
#include "notebook.h"

HPN_NOTEBOOK("command_interface",
             "# The command interface\n\nHeld-out MSE of freeze + g on operator 3 (N = 64) with u at three lossiness "
             "levels, beside f* with the true actions (docs/method.md §4); mean +/- std over seeds 0, 1, 2.") {

  // %% [markdown]
  // ## 1. f* once, u at each level

  // %%
  constexpr int kShots = 64;
  hpn::studies::AdaptationStudyOptions options = nb.adaptation_options();
  const hpn::studies::CommandInterfaceStudy study = hpn::studies::RunCommandInterfaceStudy(options, kShots, nb.context());
  nb.Record(study.report);
  std::vector<std::string> labels;
  std::vector<double> means, stds;
  const double physics = study.physics_with_true_actions();
  for (size_t i = 0; i < study.levels.size(); ++i) {
    const hpn::MeanAndStd mse = study.by_level[i].Summary(&hpn::studies::AdaptationErrors::heldout_mse);
    labels.push_back(hpn::models::ToString(study.levels[i]));
    means.push_back(mse.mean);
    stds.push_back(mse.std);
  }

  // %% [markdown]
  // ## 2. Table, figure and what they say

  // %%
  std::vector<std::vector<std::string>> rows;
  for (size_t i = 0; i < labels.size(); ++i) {
    rows.push_back({labels[i], hpn::notebook::FormatMeanStd(means[i], stds[i]), hpn::notebook::Format(means[i] / physics, 3) + "x"});
  }
  rows.push_back({"f* with the true actions", hpn::notebook::Format(physics), "1x"});
  nb.Table({"u", "held-out MSE, freeze + g", "over f* with true actions"}, rows);
  labels.push_back("true actions");
  means.push_back(physics);
  stds.push_back(0.0);
  nb.BarPlot("heldout_mse.svg", "Held-out MSE of freeze + g per command level", "held-out MSE", labels, means, stds, true);
  const hpn::studies::CommandInterfaceFigures figures = hpn::studies::ReadCommandInterface(study);
  const bool ordered = figures.coarser_is_worse;
  const std::string level = hpn::studies::CommandInterfaceOutcome(figures).level;
  nb.json()["outcome"] = hpn::internal::FieldsToJson(figures);
  nb.json()["outcome"]["level"] = level;
  nb.Markdown("**Outcome (" + level +
              ").** The coarser u, the worse freeze + g (" + hpn::notebook::Format(means[0]) + " / " +
              hpn::notebook::Format(means[1]) + " / " + hpn::notebook::Format(means[2]) + "), while f* with the true "
              "actions stays at " + hpn::notebook::Format(physics) + ": the error is the interface's, not the physics'" +
              (ordered ? "." : " (the order oracle <= mid <= coarse does not hold on this world)."));
}
