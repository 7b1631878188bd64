// %% [markdown]
// # Pixel multistep: wrong actions compound, a new nuisance does not
//
// docs/method.md §7. The joint-primary pixel model on rendered arm7 frames, unrolled H
// steps from one frame: Enc(o_t) is held fixed while delta is summed over
// a_t .. a_{t+H-1}, as the paper does. On held-out windows that start at moving
// transitions, the error at the horizon with another window's action sequence and with
// o_t drawn again under a fresh c (do(c)), each over the error with the true inputs.
// The paper (DROID) sees wrong-action ratios 1.9 / 7.3 / 13.7 at H = 1 / 5 / 10 while the
// appearance ratios stay near 1. Beside it, the proprioceptive oracle f unrolled on the
// same windows. Every seed repeats the whole pipeline.
//
// Run: `pixel_multistep [--seed S] [--quick] [--out DIR]`.

// %%
#include <map>
#include <string>

#include "hpn/studies/pixel_studies.h"
#include "notebook.h"

HPN_NOTEBOOK("pixel_multistep",
             "# Pixel multistep: wrong actions compound, a new nuisance does not\n\n"
             "The joint-primary pixel model unrolled over H steps from a fixed Enc(o_t) (docs/method.md §7); mean "
             "+/- std over whole-pipeline seeds.") {

  // %% [markdown]
  // ## 1. The study

  // %%
  hpn::studies::PixelStudyOptions options = nb.pixel_options();
  using hpn::studies::ByHorizon, hpn::studies::PixelMultistepRun;
  const auto study = nb.RecordPixelStudy(hpn::studies::RunPixelMultistepStudy, options);

  // %% [markdown]
  // ## 2. Table, figure and what they say

  // %%
  const std::map<int, std::string> paper = {{1, "1.9 +/- 0.2"}, {5, "7.3 +/- 2.5"}, {10, "13.7 +/- 0.6"}};
  std::vector<std::vector<std::string>> rows;
  hpn::notebook::Series wrong{"wrong actions / true", {}, {}, {}}, appearance{"do(c) / true", {}, {}, {}},
      oracle{"oracle f: wrong / true", {}, {}, {}};
  for (const int h : options.horizons) {
    const std::string k = std::to_string(h);
    const auto at = [&](ByHorizon PixelMultistepRun::*figure) {
      return study.Summary([&](const PixelMultistepRun& r) { return (r.*figure).at(k); });
    };
    const hpn::MeanAndStd w = at(&PixelMultistepRun::wrong_action_ratio), a = at(&PixelMultistepRun::appearance_ratio),
                          o = at(&PixelMultistepRun::oracle_wrong_action_ratio);
    const auto it = paper.find(h);
    rows.push_back({k, hpn::notebook::FormatMeanStd(w), hpn::notebook::FormatMeanStd(a),
                    hpn::notebook::FormatMeanStd(at(&PixelMultistepRun::appearance_sensitivity)),
                    hpn::notebook::Format(at(&PixelMultistepRun::mse_true).mean), hpn::notebook::FormatMeanStd(o),
                    it == paper.end() ? "" : it->second});
    for (auto* s : {&wrong, &appearance, &oracle}) s->x.push_back(h);
    wrong.y.push_back(w.mean);
    wrong.err.push_back(w.std);
    appearance.y.push_back(a.mean);
    appearance.err.push_back(a.std);
    oracle.y.push_back(o.mean);
    oracle.err.push_back(o.std);
  }
  nb.Table({"H", "ratios.wrong_action", "ratios.appearance", "sensitivity.appearance", "MSE true (rad^2)",
            "oracle f: wrong / true", "paper wrong-action (DROID)"},
           rows);
  nb.LinePlot("ratios.svg", "Pixel model unrolled H steps: error ratios at the horizon", "horizon H (steps)",
              "MSE_x / MSE_true", {wrong, appearance}, false, true);
  nb.LinePlot("oracle.svg", "Beside it: the proprioceptive f unrolled on the same windows", "horizon H (steps)",
              "MSE wrong / MSE true", {oracle, wrong}, false, true);
  // The paper's picture: the wrong-action ratio grows with H and stays above the
  // appearance ratio at every H.
  bool grows = true, above = true;
  for (size_t i = 0; i < wrong.y.size(); ++i) {
    if (i > 0 && !(wrong.y[i] > wrong.y[i - 1])) grows = false;
    if (!(wrong.y[i] > appearance.y[i])) above = false;
  }
  nb.json()["outcome"] = {{"wrong_action_grows_with_horizon", grows}, {"wrong_action_above_appearance", above}};
  nb.Markdown(std::string("**Outcome.** ") +
              (grows ? "The wrong-action ratio grows with H, as in the paper: a wrong action sequence drifts further "
                       "with every step. "
                     : "The wrong-action ratio does not grow with H here, unlike the paper. ") +
              (above ? "At every H it stays above the appearance ratio: a new nuisance does not turn into apparent "
                       "dynamics."
                     : "At some H the appearance ratio reaches the wrong-action ratio: there the encoder's "
                       "sensitivity to c is as large as the action's effect."));
}
