// %% [markdown]
// # The wrong-action hinge: how hard to push f to use the action
//
// docs/method.md §4. f is trained (without operator 3) with the hinge
// beta * mean(max(0, margin - (e_shuffled - e_true))) at three settings: off, moderate
// (beta 0.1, margin 1 standardised unit) and over-hard (beta 10, margin 10). For each:
// f's shuffle ratio on the test episodes of the other operators, and the low-shot freeze
// gain on operator 3 (scratch's held-out MSE over freeze's at N = 16). The paper: a
// moderate beta keeps a large ratio and the low-shot gain; an over-hard one keeps the
// ratio and destroys transfer.
//
// Run: `hinge_sweep [--seed S] [--quick] [--out DIR]`.

// %%
#include "hpn/studies/adaptation_studies.h"
#include "hpn/studies/outcomes.h"
#include "notebook.h"

HPN_NOTEBOOK("hinge_sweep",
             "# The wrong-action hinge\n\nShuffle ratio of f and low-shot freeze gain (N = 16, operator 3 held out) "
             "for the hinge off, moderate and over-hard (docs/method.md §4); gains are mean +/- std over seeds 0, 1, 2.") {

  // %% [markdown]
  // ## 1. Three f* and their readouts

  // %%
  constexpr int kShots = 16;
  hpn::studies::AdaptationStudyOptions options = nb.adaptation_options();
  const std::vector<hpn::studies::HingeSetting> settings = {{"off", 0.0, 1.0}, {"moderate", 0.1, 1.0},
                                                            {"over-hard", 10.0, 10.0}};
  const hpn::studies::HingeSweep sweep = hpn::studies::RunHingeSweep(options, settings, kShots, nb.context());
  nb.Record(sweep.report);
  std::vector<std::string> labels;
  std::vector<double> ratios, gains, gain_stds;
  std::vector<std::vector<std::string>> rows;
  for (const hpn::studies::HingeSettingResult& r : sweep.settings) {
    const hpn::MeanAndStd gain = r.runs.Summary(&hpn::studies::HingeRun::freeze_gain);
    labels.push_back(r.setting.name);
    ratios.push_back(r.shuffle_ratio);
    gains.push_back(gain.mean);
    gain_stds.push_back(gain.std);
    rows.push_back({r.setting.name, hpn::notebook::Format(r.setting.beta), hpn::notebook::Format(r.setting.margin),
                    hpn::notebook::Format(ratios.back()) + "x", hpn::notebook::FormatMeanStd(gains.back(), gain_stds.back())});
  }

  // %% [markdown]
  // ## 2. Table, figures and what they say

  // %%
  nb.Table({"hinge", "beta", "margin", "shuffle ratio", "freeze gain (scratch / freeze MSE)"}, rows);
  nb.BarPlot("shuffle_ratio.svg", "Shuffle ratio of f per hinge setting", "MSE_shuffled / MSE_true", labels, ratios, {}, true);
  nb.BarPlot("freeze_gain.svg", "Low-shot freeze gain per hinge setting (N = 16)", "scratch / freeze held-out MSE", labels,
             gains, gain_stds);
  const hpn::studies::HingeSweepFigures figures = hpn::studies::ReadHingeSweep(sweep);
  const bool moderate_keeps = figures.moderate_keeps_ratio_and_gain;
  const bool overhard_destroys = figures.over_hard_loses_gain;
  const bool overhard_keeps_ratio = figures.over_hard_keeps_ratio;
  const std::string level = hpn::studies::HingeSweepOutcome(figures).level;
  nb.json()["outcome"] = hpn::internal::FieldsToJson(figures);
  nb.json()["outcome"]["level"] = level;
  nb.Markdown("**Outcome (" + level +
              ").** The moderate hinge " + (moderate_keeps ? "keeps" : "does not keep") +
              " both the shuffle ratio and the freeze gain; the over-hard one " +
              (overhard_destroys ? "loses transfer (a lower freeze gain)" : "does not lose transfer here") + " and " +
              (overhard_keeps_ratio ? "keeps the shuffle ratio, as in the paper"
                                    : "unlike the paper also lowers the shuffle ratio") +
              " (" + hpn::notebook::Format(ratios[2]) + "x against " + hpn::notebook::Format(ratios[0]) +
              "x without the hinge)" +
              (overhard_keeps_ratio ? std::string(".")
                                    : std::string(": forcing a margin of 10 standardised units distorts f for every action.")));
}
