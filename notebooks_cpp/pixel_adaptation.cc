// %% [markdown]
// # Pixel low-shot adaptation: freeze Enc and probe, adapt delta
//
// docs/method.md §7. The joint-primary pixel model pretrained on rendered arm7 frames of
// all operators but a few held out; then N cam0 transitions of the held-out operators
// (the same draws nested across N) under three regimes -- freeze (Enc and probe held,
// delta adapted), finetune (every part from the pretrained values) and scratch (a new
// model on the N transitions alone) -- for the same number of Adam steps; the next-joint
// MSE on the held-out operators' other episodes, against the pretrained model as it is
// (zero-shot) and the proprioceptive oracle f. The paper (DROID) sees freeze below
// scratch at low N (0.29 vs 1.01 at N = 16) and a proprioceptive oracle near 0.007.
// Every seed repeats the whole pipeline.
//
// Run: `pixel_adaptation [--seed S] [--quick] [--out DIR]`.

// %%
#include <algorithm>
#include <limits>

#include "hpn/studies/pixel_studies.h"
#include "notebook.h"

HPN_NOTEBOOK("pixel_adaptation",
             "# Pixel low-shot adaptation: freeze Enc and probe, adapt delta\n\n"
             "Freeze, finetune and scratch over N transitions of held-out operators (docs/method.md §7); mean +/- std "
             "over whole-pipeline seeds.") {

  // %% [markdown]
  // ## 1. The study

  // %%
  hpn::studies::PixelStudyOptions options = nb.pixel_options();
  using hpn::models::AdaptationRegime;
  using hpn::studies::PixelAdaptationRun;
  const auto study = nb.RecordPixelStudy(hpn::studies::RunPixelAdaptationStudy, options);
  const auto mse = [&study](AdaptationRegime regime, int n) {
    return study.Summary([&](const PixelAdaptationRun& r) { return r.At(regime, n); });
  };
  const hpn::MeanAndStd zero_shot_mse = study.Summary(&PixelAdaptationRun::zero_shot);
  const hpn::MeanAndStd oracle_mse = study.Summary(&PixelAdaptationRun::oracle);

  // %% [markdown]
  // ## 2. Table, figure and what they say

  // %%
  const std::vector<AdaptationRegime> regimes = {AdaptationRegime::kFreeze, AdaptationRegime::kFinetune,
                                                 AdaptationRegime::kScratch};
  std::vector<std::vector<std::string>> rows;
  std::vector<hpn::notebook::Series> curves;
  for (const AdaptationRegime regime : regimes) curves.push_back({hpn::models::ToString(regime), {}, {}, {}});
  hpn::notebook::Series zero_shot{"zero-shot (pretrained)", {}, {}, {}}, oracle{"proprioceptive oracle f", {}, {}, {}};
  int freeze_beats_scratch = 0;
  for (const int n : options.shots) {
    std::vector<std::string> row = {std::to_string(n)};
    for (size_t r = 0; r < regimes.size(); ++r) {
      const hpn::MeanAndStd m = mse(regimes[r], n);
      row.push_back(hpn::notebook::FormatMeanStd(m));
      curves[r].x.push_back(n);
      curves[r].y.push_back(m.mean);
      curves[r].err.push_back(m.std);
    }
    if (mse(AdaptationRegime::kFreeze, n).mean < mse(AdaptationRegime::kScratch, n).mean) ++freeze_beats_scratch;
    rows.push_back(row);
    for (auto* s : {&zero_shot, &oracle}) s->x.push_back(n);
    zero_shot.y.push_back(zero_shot_mse.mean);
    oracle.y.push_back(oracle_mse.mean);
  }
  nb.Table({"N", "freeze + delta", "finetune", "scratch"}, rows);
  nb.Table({"reference", "next-joint MSE (rad^2)"},
           {{"zero-shot: the pretrained model as it is", hpn::notebook::FormatMeanStd(zero_shot_mse)},
            {"proprioceptive oracle f (pretraining operators)", hpn::notebook::FormatMeanStd(oracle_mse)}});
  std::vector<hpn::notebook::Series> plotted = curves;
  plotted.push_back(zero_shot);
  plotted.push_back(oracle);
  nb.LinePlot("low_shot.svg", "Pixel low-shot next-joint error on held-out operators", "adaptation transitions N",
              "next-joint MSE (rad^2)", plotted, true, true);
  double best = std::numeric_limits<double>::infinity();
  for (const auto& curve : curves) {
    for (const double y : curve.y) best = std::min(best, y);
  }
  const double best_over_oracle = best / oracle_mse.mean;
  const int smallest = options.shots.front();
  const bool low_n = mse(AdaptationRegime::kFreeze, smallest).mean < mse(AdaptationRegime::kScratch, smallest).mean;
  nb.json()["outcome"] = {{"freeze_beats_scratch_at_smallest_n", low_n},
                          {"best_regime_over_oracle", best_over_oracle},
                          {"freeze_beats_scratch_budgets", freeze_beats_scratch},
                          {"budgets", static_cast<int>(options.shots.size())}};
  nb.Markdown(std::string("**Outcome.** ") +
              (low_n ? "At the smallest N, freezing Enc and probe and adapting delta alone beats training from scratch, "
                       "as in the paper: the pretrained readout of the joints carries over to new operators. "
                     : "At the smallest N, freezing does not beat scratch here, unlike the paper. ") +
              "Freeze beats scratch on " + std::to_string(freeze_beats_scratch) + " of " +
              std::to_string(options.shots.size()) + " budgets. " +
              (best_over_oracle > 10.0
                   ? "Every regime stays more than ten times above the proprioceptive oracle: pixels are an "
                     "observation channel into the joints, not a replacement for them."
                   : "The best regime comes within ten times of the proprioceptive oracle."));
}
