// %% [markdown]
// # Pixel nuisance: appearance, second camera and wrong actions
//
// docs/method.md §7. Frames o = r(z, c) of the arm7 world from two exterior cameras; the
// joint-primary pixel model z = Enc(o), j = probe(z), j' = j + delta(z, a) trained on
// cam0. On held-out episodes: the next-joint error under do(c) (the same states drawn
// again under a new nuisance) and with shuffled actions over the clean error, from cam1
// (never trained on) over cam0's, and cam1 under do(c) over cam1's. The paper (DROID)
// sees appearance 0.988 +/- 0.054, second camera 1.42 +/- 0.06, wrong actions 9.5 +/- 3.7.
// Since a held-out frame's own c is as new to the model as a redrawn one, the appearance
// ratio is ~1 for any model; the paired sensitivities (how far the prediction itself
// moves) are the evidence. Every seed repeats the whole pipeline: world, rendering,
// split, training, draws.
//
// Run: `pixel_nuisance [--seed S] [--quick] [--out DIR]`.

// %%
#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <random>
#include <tuple>
#include <type_traits>
#include <utility>

#include "hpn/models/pixels/observation_model.h"
#include "hpn/models/pixels/rendered_observations.h"
#include "hpn/png_image.h"
#include "hpn/rng.h"
#include "hpn/studies/outcomes.h"
#include "hpn/studies/pixel_studies.h"
#include "notebook.h"

HPN_NOTEBOOK("pixel_nuisance",
             "# Pixel nuisance: appearance, second camera and wrong actions\n\n"
             "The joint-primary pixel model on rendered frames (arm7's unless --world says otherwise; docs/method.md §7); "
             "mean +/- std over "
             "whole-pipeline seeds.") {

  // %% [markdown]
  // ## 1. What the cameras see: one state under several c, from cam0 and cam1

  // %%
  hpn::studies::PixelStudyOptions options = nb.pixel_options();
  // The appearance-consistency term's curve (section 5): the model trained again at each weight.
  options.appearance_weights = nb.quick() ? std::vector<double>{0.0, 100.0} : std::vector<double>{0.0, 1.0, 10.0, 100.0, 1000.0};
  {
    const std::unique_ptr<hpn::worlds::World> world = options.MakeWorld();
    const hpn::Dataset sample = world->Generate(nb.seed());
    auto r = world->Scene({.image_size = 64});
    if (!r) throw std::invalid_argument("--world " + world->name() + " has no camera scene to render");
    std::mt19937_64 rng(hpn::DeriveSeed(nb.seed(), hpn::models::kRenderSeedStream));
    std::vector<std::vector<uint8_t>> frames;
    for (int cam = 0; cam < 2; ++cam) {
      for (int k = 0; k < 5; ++k) {
        const hpn::models::Nuisance c = k == 0 ? r->nominal() : options.rendering.ranges.Sample(rng, r->nominal());
        frames.push_back(r->Render(sample.episodes[0].states.col(20), cam, c).rgb);
      }
    }
    std::vector<const std::vector<uint8_t>*> pointers;
    for (const auto& f : frames) pointers.push_back(&f);
    const hpn::ImageGrid grid = hpn::TileFrames(pointers, 64, 64, 5);
    hpn::WritePng(nb.out() / "frames.png", grid.height, grid.width, grid.rgb);
    nb.Markdown("![One state of episode 0 (step 20): the scene's own c, then four drawn c; top cam0, bottom "
                "cam1](frames.png)\n\n*One state of episode 0 at step 20, 64 x 64: the scene's own c, then four draws "
                "of c; top row cam0, bottom row cam1.*");
  }

  // %% [markdown]
  // ## 2. The study

  // %%
  using hpn::studies::AppearanceCurvePoint, hpn::studies::BaselineReadout, hpn::studies::NuisanceReadout,
      hpn::studies::PixelNuisanceRun;
  const auto study = nb.RecordPixelStudy(hpn::studies::RunPixelNuisanceStudy, options);

  // %% [markdown]
  // ## 3. Table, figure and what they say

  // %%
  using Ratio = double hpn::studies::NuisanceRatios::*;
  using Sensitivity = double hpn::studies::NuisanceSensitivity::*;
  const std::vector<std::tuple<std::string, Ratio, std::string>> readouts = {
      {"appearance", &hpn::studies::NuisanceRatios::appearance, "0.988 +/- 0.054"},
      {"second_camera", &hpn::studies::NuisanceRatios::second_camera, "1.42 +/- 0.06"},
      {"appearance_second_camera", &hpn::studies::NuisanceRatios::appearance_second_camera, "0.984 +/- 0.067"},
      {"wrong_action", &hpn::studies::NuisanceRatios::wrong_action, "9.5 +/- 3.7"}};
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> labels;
  std::vector<double> values, errors;
  for (const auto& [key, ratio, paper] : readouts) {
    const hpn::MeanAndStd m = study.Summary([ratio](const PixelNuisanceRun& r) { return r.ratios.*ratio; });
    rows.push_back({"ratios." + key, hpn::notebook::FormatMeanStd(m.mean, hpn::notebook::ErrorBar(m)), paper});
    labels.push_back(key);
    values.push_back(m.mean);
    errors.push_back(hpn::notebook::ErrorBar(m));
  }
  nb.Table({"readout", "hpn (arm7 pixels)", "paper (DROID)"}, rows);
  nb.BarPlot("ratios.svg", "Next-joint error ratios (cam1 under do(c): over cam1's error; the rest over cam0's)",
             "MSE_x / MSE_reference", labels, values, errors, true);
  std::vector<std::string> sensitivity_labels;
  std::vector<double> sensitivity_values, sensitivity_errors;
  std::vector<std::vector<std::string>> sensitivity_rows;
  for (const auto& [key, sensitivity] : {std::pair<const char*, Sensitivity>{"appearance", &hpn::studies::NuisanceSensitivity::appearance},
                                         {"appearance_second_camera", &hpn::studies::NuisanceSensitivity::appearance_second_camera},
                                         {"wrong_action", &hpn::studies::NuisanceSensitivity::wrong_action}}) {
    const hpn::MeanAndStd m = study.Summary([sensitivity](const PixelNuisanceRun& r) { return r.sensitivity.*sensitivity; });
    sensitivity_rows.push_back(
        {std::string("sensitivity.") + key, hpn::notebook::FormatMeanStd(m.mean, hpn::notebook::ErrorBar(m))});
    sensitivity_labels.push_back(key);
    sensitivity_values.push_back(m.mean);
    sensitivity_errors.push_back(hpn::notebook::ErrorBar(m));
  }
  nb.Markdown("How far the prediction itself moves under each intervention, paired per transition: mean "
              "|j_hat'(intervened) - j_hat'(clean)|^2 over the clean next-joint MSE. 0 for a model that ignores c.");
  nb.Table({"readout", "hpn (arm7 pixels)"}, sensitivity_rows);
  nb.BarPlot("sensitivity.svg", "Paired sensitivity of the next-joint prediction", "mean |change|^2 / MSE_clean",
             sensitivity_labels, sensitivity_values, sensitivity_errors, true);
  nb.Table({"next-joint MSE (rad^2)", "value"},
           {{"pixel model, clean",
             hpn::notebook::Format(study.Summary([](const PixelNuisanceRun& r) { return r.next_joint_mse.clean; }).mean)},
            {"proprioceptive oracle (joint-space f)",
             hpn::notebook::Format(study.Summary([](const PixelNuisanceRun& r) { return r.next_joint_mse.oracle; }).mean)},
            {"probe: mean squared error of probe(Enc(o)) against j",
             hpn::notebook::Format(study.Summary([](const PixelNuisanceRun& r) { return r.probe_mse; }).mean)}});

  // %% [markdown]
  // ## 4. Against the two baselines
  //
  // The same readouts, through a probe fitted on each baseline's frozen Enc(o) and read
  // at z + T(z, a) (only T carries the action): latent
  // consistency alone (Enc and T trained on |z + T(z, a) - Enc(o')|^2; the paper's
  // failure mode is collapse to action-insensitivity) and an entangled next-frame
  // predictor (T in a frozen random encoder's feature space, which keeps appearance).

  // %%
  struct ModelRow {
    std::string key, label;
    std::function<const NuisanceReadout&(const PixelNuisanceRun&)> readout;
    std::function<std::optional<double>(const PixelNuisanceRun&)> share;  // the encoder's appearance share
  };
  std::vector<ModelRow> models = {{"joint_primary", "joint-primary",
                                   [](const PixelNuisanceRun& r) -> const NuisanceReadout& { return r; },
                                   [](const PixelNuisanceRun& r) { return r.encoder_appearance_share; }}};
  const bool has_baselines = study.runs.front().baselines.has_value();
  const auto baseline = [](const char* name) {
    return [name](const PixelNuisanceRun& r) -> const BaselineReadout& { return r.baselines->at(name); };
  };
  if (has_baselines) {
    for (const auto& [key, label] : {std::pair<const char*, const char*>{"latent_only", "latent consistency only"},
                                     {"entangled", "entangled next-frame (frozen encoder)"}}) {
      const auto of = baseline(key);
      models.push_back({key, label, [of](const PixelNuisanceRun& r) -> const NuisanceReadout& { return of(r); },
                        [of](const PixelNuisanceRun& r) { return of(r).encoder_appearance_share; }});
    }
  }
  std::vector<std::vector<std::string>> model_rows;
  std::vector<std::string> model_labels;
  std::vector<double> model_appearance, model_appearance_err, model_wrong, model_wrong_err;
  for (const ModelRow& m : models) {
    const auto cell = [&](const auto& figure) {
      return hpn::notebook::FormatMeanStd(study.Summary([&](const PixelNuisanceRun& r) { return figure(m.readout(r)); }));
    };
    const hpn::MeanAndStd share = study.Summary(m.share);
    const hpn::MeanAndStd wrong = study.Summary([&](const PixelNuisanceRun& r) { return m.readout(r).ratios.wrong_action; });
    model_rows.push_back(
        {m.label, hpn::notebook::FormatMeanStd(wrong),
         cell([](const NuisanceReadout& x) { return x.sensitivity.wrong_action; }),
         cell([](const NuisanceReadout& x) { return x.sensitivity.appearance; }),
         cell([](const NuisanceReadout& x) { return x.ratios.appearance; }),
         cell([](const NuisanceReadout& x) { return x.ratios.second_camera; }), hpn::notebook::FormatMeanStd(share),
         hpn::notebook::Format(study.Summary([&](const PixelNuisanceRun& r) { return m.readout(r).next_joint_mse.clean; }).mean)});
    model_labels.push_back(m.key);
    const auto value = [](double x) { return std::isnan(x) ? 0.0 : x; };
    model_appearance.push_back(value(share.mean));
    model_appearance_err.push_back(value(share.std));
    model_wrong.push_back(value(wrong.mean));
    model_wrong_err.push_back(value(wrong.std));
  }
  nb.Table({"model", "ratios.wrong_action", "sensitivity.wrong_action", "sensitivity.appearance", "ratios.appearance",
            "ratios.second_camera", "Enc appearance share", "MSE clean (rad^2)"},
           model_rows);
  nb.Markdown("*Enc appearance share*: half of mean |Enc(o under a new c) - Enc(o)|^2 over the spread of Enc(o) "
              "across the evaluated frames -- the part of each encoder's variance that comes from c (0: it ignores c; "
              "1: it sees nothing else), dimensionless, so the three encoders compare (the next-joint sensitivities are "
              "each over the model's own clean error, which differs by model).");
  nb.BarPlot("models_appearance.svg", "How much of each encoder's variation a new c moves",
             "encoder_appearance_share", model_labels, model_appearance, model_appearance_err, true);
  nb.BarPlot("models_wrong_action.svg", "Each model's next-joint error with shuffled actions over its clean error",
             "ratios.wrong_action", model_labels, model_wrong, model_wrong_err, true);
  if (has_baselines) {
    std::vector<std::vector<std::string>> latent_rows;
    for (size_t i = 1; i < models.size(); ++i) {
      const auto of = baseline(models[i].key.c_str());
      const auto figure = [&](const auto& x) {
        return study.Summary([&](const PixelNuisanceRun& r) { return x(of(r)); });
      };
      latent_rows.push_back(
          {models[i].label,
           hpn::notebook::FormatMeanStd(figure([](const BaselineReadout& b) { return b.latent_wrong_action_ratio; })),
           hpn::notebook::FormatMeanStd(figure([](const BaselineReadout& b) { return b.latent_appearance_sensitivity; })),
           hpn::notebook::FormatMeanStd(figure([](const BaselineReadout& b) { return b.latent_spread_over_initial; })),
           hpn::notebook::Format(figure([](const BaselineReadout& b) { return b.latent_effective_dims; }).mean) + " (" +
               hpn::notebook::Format(figure([](const BaselineReadout& b) { return b.initial_latent_effective_dims; }).mean) +
               ")",
           hpn::notebook::Format(figure([](const BaselineReadout& b) { return b.probe_train_mse; }).mean)});
    }
    nb.Markdown("In each baseline's own latent space (the error of z + T(z, a) against Enc(o')), how much of its "
                "initial spread the latent kept (1 for the frozen encoder) and how many directions it uses (the "
                "participation ratio of its covariance, which a latent that only shrinks keeps):");
    nb.Table({"baseline", "latent ratios.wrong_action", "latent sensitivity.appearance", "latent spread / initial",
              "effective dims (initial)", "probe MSE on its training frames (rad^2)"},
             latent_rows);
    const hpn::studies::PixelBaselineFigures figures = hpn::studies::ReadPixelBaselines(study);
    nb.json()["baseline_outcome"] = hpn::internal::FieldsToJson(figures);
    nb.Markdown(std::string("**Baselines.** ") +
                (figures.latent_only_less_action_sensitive
                     ? "Latent consistency alone reads the action less than the joint-primary model does "
                       "(its wrong-action ratio is lower), as the paper warns. "
                     : "Latent consistency alone reads the action at least as well as the joint-primary model "
                       "here, unlike the paper. ") +
                (figures.entangled_more_appearance_sensitive
                     ? "A new c moves more of the entangled predictor's encoding than of the "
                       "joint-primary model's, as in the paper: its features keep the appearance."
                     : "A new c moves no more of the entangled predictor's encoding than of the "
                       "joint-primary model's, unlike the paper."));
  }

  // %% [markdown]
  // ## 5. The appearance-consistency term: its weight as a curve
  //
  // The optional term of the joint-primary objective, w |Enc(o) - Enc(o~)|^2 with o~ the
  // same training state rendered again under a fresh c. The model is trained again at
  // each weight (same seed, corpus and minibatches), so only w differs between points.

  // %%
  {
    const std::vector<double> weights = study.runs.front().AppearanceWeights();
    const double smallest = weights.size() > 1 ? weights[1] : 1.0;
    hpn::notebook::Series share{"Enc appearance share", {}, {}, {}}, moved{"sensitivity.appearance", {}, {}, {}},
        wrong{"ratios.wrong_action", {}, {}, {}}, second{"ratios.second_camera", {}, {}, {}};
    std::vector<std::vector<std::string>> curve_rows;
    std::vector<std::vector<double>> curve_csv;
    for (const double w : weights) {
      const std::string key = hpn::studies::AppearanceCurveKey(w);
      const auto point = [&](const auto& figure) {
        return study.Summary([&](const PixelNuisanceRun& r) { return figure(r.appearance_curve->at(key)); });
      };
      const hpn::MeanAndStd point_share = point([](const AppearanceCurvePoint& p) { return p.encoder_appearance_share; });
      const hpn::MeanAndStd point_moved = point([](const AppearanceCurvePoint& p) { return p.sensitivity.appearance; });
      const hpn::MeanAndStd point_wrong = point([](const AppearanceCurvePoint& p) { return p.ratios.wrong_action; });
      const hpn::MeanAndStd point_second = point([](const AppearanceCurvePoint& p) { return p.ratios.second_camera; });
      const double mse_clean = point([](const AppearanceCurvePoint& p) { return p.next_joint_mse_clean; }).mean;
      const auto value = [](double x) { return std::isnan(x) ? 0.0 : x; };
      const double x = w > 0.0 ? w : smallest / 3.0;  // w = 0 drawn left of the smallest weight (log axis)
      for (auto [series, figure] : {std::pair{&share, point_share}, std::pair{&moved, point_moved},
                                    std::pair{&wrong, point_wrong}, std::pair{&second, point_second}}) {
        series->x.push_back(x);
        series->y.push_back(value(figure.mean));
        series->err.push_back(value(figure.std));
      }
      curve_rows.push_back({key, hpn::notebook::FormatMeanStd(point_share), hpn::notebook::FormatMeanStd(point_moved),
                            hpn::notebook::FormatMeanStd(point_wrong), hpn::notebook::FormatMeanStd(point_second),
                            hpn::notebook::Format(mse_clean)});
      curve_csv.push_back({w, share.y.back(), share.err.back(), moved.y.back(), moved.err.back(), wrong.y.back(),
                           wrong.err.back(), second.y.back(), second.err.back(), mse_clean});
    }
    nb.Table({"weight w", "Enc appearance share", "sensitivity.appearance", "ratios.wrong_action", "ratios.second_camera",
              "MSE clean (rad^2)"},
             curve_rows);
    nb.Csv("appearance_curve.csv",
           {"weight", "share", "share_std", "sensitivity_appearance", "sensitivity_appearance_std", "wrong_action",
            "wrong_action_std", "second_camera", "second_camera_std", "mse_clean"},
           curve_csv);
    nb.LinePlot("appearance_curve_share.svg", "What a new c moves, over the appearance weight (w = 0 drawn at the left end)",
                "appearance weight w", "share / sensitivity", {share, moved}, true, false);
    nb.LinePlot("appearance_curve_ratios.svg", "Wrong-action and second-camera ratios over the appearance weight",
                "appearance weight w", "MSE ratio", {wrong, second}, true, true);
    const hpn::studies::AppearanceCurveFigures best = hpn::studies::ReadAppearanceCurve(study);
    nb.json()["appearance_curve_outcome"] = hpn::internal::FieldsToJson(best);
    nb.json()["appearance_curve_outcome"]["rule"] = hpn::studies::kBestAppearanceWeightRule;
    nb.Markdown(std::string("**Appearance term.** ") +
                (best.best_weight > weights.front()
                     ? "w = " + hpn::studies::AppearanceCurveKey(best.best_weight) +
                           " leaves the least of Enc's variation to c without giving up the joints (share " +
                           hpn::notebook::Format(best.share_at_zero.value_or(std::nan(""))) + " at w = 0, " +
                           hpn::notebook::Format(best.share_at_best.value_or(std::nan(""))) + "; clean error x" +
                           hpn::notebook::Format(best.mse_clean_at_best_over_at_zero) + ", wrong-action ratio x" +
                           hpn::notebook::Format(best.wrong_action_at_best_over_at_zero) + ", second-camera ratio x" +
                           hpn::notebook::Format(best.second_camera_at_best_over_at_zero) + ")."
                     : "No weight lowers Enc's appearance share without raising the clean error by more than 25%.") +
                " Weights whose clean error grows past that, or whose encoder stops varying (no share), trade the "
                "joints for invariance.");
  }

  const hpn::studies::PixelNuisanceFigures figures = hpn::studies::ReadPixelNuisance(study);
  const hpn::studies::Outcome outcome = hpn::studies::PixelNuisanceOutcome(figures);
  const std::string& level = outcome.level;
  nb.json()["outcome"] = hpn::internal::FieldsToJson(figures);
  nb.json()["outcome"]["level"] = level;
  nb.json()["outcome"]["rule"] = hpn::studies::kPixelNuisanceRule;
  nb.Markdown(std::string("**Outcome (") + level + ").** " +
              (level == "strong"
                   ? "A new nuisance c moves the prediction far less than wrong actions do, as in the paper: the "
                     "model reads the robot, not the lighting."
                   : level == "partial"
                         ? "A new nuisance c moves the prediction less than wrong actions do, but not by much: the "
                           "encoder has learnt to ignore c only in part on this corpus."
                         : "A new nuisance c moves the prediction as much as wrong actions or more: the encoder has "
                           "not learnt to ignore c on this corpus.") +
              " The pixel model's error is far above the proprioceptive oracle's: pixels are an observation "
              "channel into the joints, not a replacement for them.");
}
