// %% [markdown]
// # Operator fingerprint: is habit visible in the residuals of a pooled policy?
//
// docs/method.md §3. A pooled policy pi(z, u) (the pooled habit model asked for "any
// operator") leaves residuals a - pi(z, u); their means per episode and task phase are an
// episode's fingerprint, classified by the nearest operator centroid of the other
// episodes. Baselines: the majority share, and `scramble` (the phase blocks permuted
// across episodes within each phase). Paper: 0.52 vs majority 0.25, scramble 0.21.
//
// Run: `fingerprint [--seed S] [--quick] [--out DIR]`.

// %%
#include "hpn/inference/fingerprint.h"
#include "hpn/studies/readout_studies.h"
#include "hpn/studies/outcomes.h"
#include "notebook.h"

HPN_NOTEBOOK("fingerprint",
             "# Operator fingerprint\n\nLeave-one-episode-out nearest-centroid accuracy on every episode's "
             "phase-mean residuals of a pooled policy, against the majority share and the scramble control "
             "(docs/method.md §3); mean +/- std over scramble seeds 0, 1, 2.") {

  // %% [markdown]
  // ## 1. World, pooled policy, fingerprints
  //
  // The policy is trained on the train episodes; the fingerprints are taken on all
  // episodes, since the classifier needs several per operator (its residuals carry no
  // operator label: pi is asked for "any operator").

  // %%
  const hpn::studies::StudyWorld w = hpn::studies::MakeStudyWorld(nb.world_options(), nb.seed(), {false, false, true});
  hpn::studies::SeededRuns<hpn::inference::FingerprintResult> study =
      hpn::studies::FingerprintOverSeeds(*w.pooled, w.data, {0, 1, 2}, nb.context());
  study.report["config"]["world"] = w.config;
  nb.Record(study.report);

  // %% [markdown]
  // ## 2. Table, figure and what they say

  // %%
  const hpn::studies::FingerprintFigures figures = hpn::studies::ReadFingerprint(study);
  const double accuracy = figures.accuracy, majority = figures.majority, scramble = figures.scramble;
  const double scramble_std = study.Std(&hpn::inference::FingerprintResult::scramble);
  nb.Table({"", "accuracy", "paper"},
           {{"fingerprint", hpn::notebook::Format(accuracy), "0.52"},
            {"majority", hpn::notebook::Format(majority), "0.25"},
            {"scramble", hpn::notebook::FormatMeanStd(scramble, scramble_std), "0.21"}});
  nb.BarPlot("accuracy.svg", "Operator identification from habit residuals", "accuracy",
             {"fingerprint", "majority", "scramble"}, {accuracy, majority, scramble}, {0.0, 0.0, scramble_std});
  const bool above = figures.above_majority(), scramble_below = figures.scramble_below_majority();
  nb.json()["outcome"] = {{"above_majority", above}, {"scramble_below_majority", scramble_below}};
  const std::string level = hpn::studies::FingerprintOutcome(figures).level;
  nb.json()["outcome"]["level"] = level;
  nb.Markdown("**Outcome (" + level + ").** The fingerprint identifies operators " +
              (above ? "above the majority share (" + hpn::notebook::Format(accuracy) + " vs " +
                           hpn::notebook::Format(majority) + (accuracy > 0.7 ? "; far above the paper's 0.52: arm7's "
                                                                                    "habits are more distinct than DROID's" : "") + ")"
                     : "no better than the majority share") +
              "; the scramble control " +
              (scramble_below ? "falls below it, as in the paper."
                              : "lands at " + hpn::notebook::Format(scramble) + ", about chance (1/K) and not below the "
                                "majority share, which equals chance when every operator has as many episodes."));
}
