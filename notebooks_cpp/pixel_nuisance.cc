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
#include <random>
#include <tuple>

#include "hpn/models/pixels/observation_model.h"
#include "hpn/models/pixels/rendered_observations.h"
#include "hpn/png_image.h"
#include "hpn/rng.h"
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
  nlohmann::json report = hpn::studies::RunPixelNuisanceStudy(options, nb.context());
  std::filesystem::remove_all(options.work_dir);  // the corpora are large; their config is in the report
  nb.Record(report);
  const nlohmann::json& mean = nb.json();
  const nlohmann::json& std = nb.json()["std"];

  // %% [markdown]
  // ## 3. Table, figure and what they say

  // %%
  const std::vector<std::pair<std::string, std::string>> readouts = {
      {"appearance", "0.988 +/- 0.054"},
      {"second_camera", "1.42 +/- 0.06"},
      {"appearance_second_camera", "0.984 +/- 0.067"},
      {"wrong_action", "9.5 +/- 3.7"}};
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> labels;
  std::vector<double> values, errors;
  for (const auto& [key, paper] : readouts) {
    const double m = mean["ratios"][key].get<double>();
    const double s = std["ratios"][key].is_null() ? 0.0 : std["ratios"][key].get<double>();
    rows.push_back({"ratios." + key, hpn::notebook::FormatMeanStd(m, s), paper});
    labels.push_back(key);
    values.push_back(m);
    errors.push_back(s);
  }
  nb.Table({"readout", "hpn (arm7 pixels)", "paper (DROID)"}, rows);
  nb.BarPlot("ratios.svg", "Next-joint error ratios (cam1 under do(c): over cam1's error; the rest over cam0's)",
             "MSE_x / MSE_reference", labels, values, errors, true);
  std::vector<std::string> sensitivity_labels;
  std::vector<double> sensitivity_values, sensitivity_errors;
  std::vector<std::vector<std::string>> sensitivity_rows;
  for (const char* key : {"appearance", "appearance_second_camera", "wrong_action"}) {
    const double m = mean["sensitivity"][key].get<double>();
    const double s = std["sensitivity"][key].is_null() ? 0.0 : std["sensitivity"][key].get<double>();
    sensitivity_rows.push_back({std::string("sensitivity.") + key, hpn::notebook::FormatMeanStd(m, s)});
    sensitivity_labels.push_back(key);
    sensitivity_values.push_back(m);
    sensitivity_errors.push_back(s);
  }
  nb.Markdown("How far the prediction itself moves under each intervention, paired per transition: mean "
              "|j_hat'(intervened) - j_hat'(clean)|^2 over the clean next-joint MSE. 0 for a model that ignores c.");
  nb.Table({"readout", "hpn (arm7 pixels)"}, sensitivity_rows);
  nb.BarPlot("sensitivity.svg", "Paired sensitivity of the next-joint prediction", "mean |change|^2 / MSE_clean",
             sensitivity_labels, sensitivity_values, sensitivity_errors, true);
  nb.Table({"next-joint MSE (rad^2)", "value"},
           {{"pixel model, clean", hpn::notebook::Format(mean["next_joint_mse"]["clean"].get<double>())},
            {"proprioceptive oracle (joint-space f)", hpn::notebook::Format(mean["next_joint_mse"]["oracle"].get<double>())},
            {"probe: mean squared error of probe(Enc(o)) against j", hpn::notebook::Format(mean["probe_mse"].get<double>())}});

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
    const nlohmann::json* mean;
    const nlohmann::json* std;
  };
  std::vector<ModelRow> models = {{"joint_primary", "joint-primary", &mean, &std}};
  if (mean.contains("baselines")) {
    models.push_back({"latent_only", "latent consistency only", &mean["baselines"]["latent_only"],
                      &std["baselines"]["latent_only"]});
    models.push_back({"entangled", "entangled next-frame (frozen encoder)", &mean["baselines"]["entangled"],
                      &std["baselines"]["entangled"]});
  }
  const auto cell = [](const ModelRow& m, const char* group, const char* key) {
    return hpn::notebook::FormatMeanStd((*m.mean)[group][key], (*m.std)[group][key]);
  };
  std::vector<std::vector<std::string>> model_rows;
  std::vector<std::string> model_labels;
  std::vector<double> model_appearance, model_appearance_err, model_wrong, model_wrong_err;
  for (const ModelRow& m : models) {
    model_rows.push_back({m.label, cell(m, "ratios", "wrong_action"), cell(m, "sensitivity", "wrong_action"),
                          cell(m, "sensitivity", "appearance"), cell(m, "ratios", "appearance"),
                          cell(m, "ratios", "second_camera"),
                          hpn::notebook::FormatMeanStd((*m.mean)["encoder_appearance_share"], (*m.std)["encoder_appearance_share"]),
                          hpn::notebook::Format((*m.mean)["next_joint_mse"]["clean"].get<double>())});
    model_labels.push_back(m.key);
    const auto value = [](const nlohmann::json& j) { return j.is_null() ? 0.0 : j.get<double>(); };
    model_appearance.push_back(value((*m.mean)["encoder_appearance_share"]));
    model_appearance_err.push_back(value((*m.std)["encoder_appearance_share"]));
    model_wrong.push_back(value((*m.mean)["ratios"]["wrong_action"]));
    model_wrong_err.push_back(value((*m.std)["ratios"]["wrong_action"]));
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
  if (mean.contains("baselines")) {
    std::vector<std::vector<std::string>> latent_rows;
    for (size_t i = 1; i < models.size(); ++i) {
      const ModelRow& m = models[i];
      latent_rows.push_back({m.label, hpn::notebook::FormatMeanStd((*m.mean)["latent"]["ratios"]["wrong_action"],
                                                                   (*m.std)["latent"]["ratios"]["wrong_action"]),
                             hpn::notebook::FormatMeanStd((*m.mean)["latent"]["sensitivity"]["appearance"],
                                                          (*m.std)["latent"]["sensitivity"]["appearance"]),
                             hpn::notebook::FormatMeanStd((*m.mean)["latent_spread_over_initial"],
                                                          (*m.std)["latent_spread_over_initial"]),
                             hpn::notebook::Format((*m.mean)["latent_effective_dims"].get<double>()) + " (" +
                                 hpn::notebook::Format((*m.mean)["initial_latent_effective_dims"].get<double>()) + ")",
                             hpn::notebook::Format((*m.mean)["probe_train_mse"].get<double>())});
    }
    nb.Markdown("In each baseline's own latent space (the error of z + T(z, a) against Enc(o')), how much of its "
                "initial spread the latent kept (1 for the frozen encoder) and how many directions it uses (the "
                "participation ratio of its covariance, which a latent that only shrinks keeps):");
    nb.Table({"baseline", "latent ratios.wrong_action", "latent sensitivity.appearance", "latent spread / initial",
              "effective dims (initial)", "probe MSE on its training frames (rad^2)"},
             latent_rows);
    const nlohmann::json& latent_only = mean["baselines"]["latent_only"];
    const nlohmann::json& entangled = mean["baselines"]["entangled"];
    const bool collapses = latent_only["ratios"]["wrong_action"].get<double>() < mean["ratios"]["wrong_action"].get<double>();
    const bool entangled_sensitive =
        entangled["encoder_appearance_share"].get<double>() > mean["encoder_appearance_share"].get<double>();
    nb.json()["baseline_outcome"] = {{"latent_only_less_action_sensitive", collapses},
                                     {"entangled_more_appearance_sensitive", entangled_sensitive}};
    nb.Markdown(std::string("**Baselines.** ") +
                (collapses ? "Latent consistency alone reads the action less than the joint-primary model does "
                             "(its wrong-action ratio is lower), as the paper warns. "
                           : "Latent consistency alone reads the action at least as well as the joint-primary model "
                             "here, unlike the paper. ") +
                (entangled_sensitive ? "A new c moves more of the entangled predictor's encoding than of the "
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
    std::vector<double> weights;
    for (const auto& [key, point] : mean["appearance_curve"].items()) weights.push_back(point["appearance_weight"].get<double>());
    std::sort(weights.begin(), weights.end());
    const double smallest = weights.size() > 1 ? weights[1] : 1.0;
    hpn::notebook::Series share{"Enc appearance share", {}, {}, {}}, moved{"sensitivity.appearance", {}, {}, {}},
        wrong{"ratios.wrong_action", {}, {}, {}}, second{"ratios.second_camera", {}, {}, {}};
    std::vector<std::vector<std::string>> curve_rows;
    std::vector<std::vector<double>> curve_csv;
    for (const double w : weights) {
      const std::string key = hpn::studies::AppearanceCurveKey(w);
      const nlohmann::json& m = mean["appearance_curve"][key];
      const nlohmann::json& s = std["appearance_curve"][key];
      const auto value = [](const nlohmann::json& j) { return j.is_number() ? j.get<double>() : 0.0; };
      const double x = w > 0.0 ? w : smallest / 3.0;  // w = 0 drawn left of the smallest weight (log axis)
      for (auto [series, group, name] : {std::tuple{&share, "", "encoder_appearance_share"},
                                         std::tuple{&moved, "sensitivity", "appearance"},
                                         std::tuple{&wrong, "ratios", "wrong_action"},
                                         std::tuple{&second, "ratios", "second_camera"}}) {
        const nlohmann::json& mv = *group ? m[group][name] : m[name];
        const nlohmann::json& sv = s.is_null() ? s : (*group ? s[group][name] : s[name]);
        series->x.push_back(x);
        series->y.push_back(value(mv));
        series->err.push_back(value(sv));
      }
      curve_rows.push_back({key, hpn::notebook::FormatMeanStd(m["encoder_appearance_share"], s.is_null() ? s : s["encoder_appearance_share"]),
                            hpn::notebook::FormatMeanStd(m["sensitivity"]["appearance"], s.is_null() ? s : s["sensitivity"]["appearance"]),
                            hpn::notebook::FormatMeanStd(m["ratios"]["wrong_action"], s.is_null() ? s : s["ratios"]["wrong_action"]),
                            hpn::notebook::FormatMeanStd(m["ratios"]["second_camera"], s.is_null() ? s : s["ratios"]["second_camera"]),
                            hpn::notebook::Format(m["next_joint_mse_clean"].get<double>())});
      curve_csv.push_back({w, share.y.back(), share.err.back(), moved.y.back(), moved.err.back(), wrong.y.back(),
                           wrong.err.back(), second.y.back(), second.err.back(), m["next_joint_mse_clean"].get<double>()});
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
    // The best weight: the lowest share among the weights whose clean error stays within
    // 1.25x of w = 0's (beyond that the term has traded the joints away; a collapsed
    // encoder has no share at all).
    const nlohmann::json& zero = mean["appearance_curve"][hpn::studies::AppearanceCurveKey(weights.front())];
    const double zero_share = zero["encoder_appearance_share"].get<double>();
    const double zero_mse = zero["next_joint_mse_clean"].get<double>();
    double best = weights.front();
    for (const double w : weights) {
      const nlohmann::json& m = mean["appearance_curve"][hpn::studies::AppearanceCurveKey(w)];
      const nlohmann::json& best_point = mean["appearance_curve"][hpn::studies::AppearanceCurveKey(best)];
      if (m["encoder_appearance_share"].is_number() && m["next_joint_mse_clean"].get<double>() <= 1.25 * zero_mse &&
          m["encoder_appearance_share"].get<double>() < best_point["encoder_appearance_share"].get<double>()) {
        best = w;
      }
    }
    const nlohmann::json& at_best = mean["appearance_curve"][hpn::studies::AppearanceCurveKey(best)];
    const auto over_zero = [&](const char* group, const char* key) {
      return at_best[group][key].get<double>() / zero[group][key].get<double>();
    };
    nb.json()["appearance_curve_outcome"] = {
        {"best_weight", best},
        {"share_at_zero", zero_share},
        {"share_at_best", at_best["encoder_appearance_share"]},
        {"wrong_action_at_best_over_at_zero", over_zero("ratios", "wrong_action")},
        {"second_camera_at_best_over_at_zero", over_zero("ratios", "second_camera")},
        {"mse_clean_at_best_over_at_zero", at_best["next_joint_mse_clean"].get<double>() / zero_mse},
        {"rule", "best: the lowest encoder_appearance_share among weights whose clean next-joint MSE is within 1.25x "
                 "of w = 0's"}};
    nb.Markdown(std::string("**Appearance term.** ") +
                (best > weights.front()
                     ? "w = " + hpn::studies::AppearanceCurveKey(best) + " leaves the least of Enc's variation to c "
                           "without giving up the joints (share " + hpn::notebook::Format(zero_share) + " at w = 0, " +
                           hpn::notebook::Format(at_best["encoder_appearance_share"].get<double>()) +
                           "; clean error x" + hpn::notebook::Format(at_best["next_joint_mse_clean"].get<double>() / zero_mse) +
                           ", wrong-action ratio x" + hpn::notebook::Format(over_zero("ratios", "wrong_action")) +
                           ", second-camera ratio x" + hpn::notebook::Format(over_zero("ratios", "second_camera")) + ")."
                     : "No weight lowers Enc's appearance share without raising the clean error by more than 25%.") +
                " Weights whose clean error grows past that, or whose encoder stops varying (no share), trade the "
                "joints for invariance.");
  }

  // strong: a new c moves the prediction less than a quarter as much as wrong actions;
  // partial: less, but not by that much; weak: as much or more.
  const double appearance = mean["sensitivity"]["appearance"].get<double>();
  const double wrong = mean["sensitivity"]["wrong_action"].get<double>();
  const std::string level = appearance < 0.25 * wrong ? "strong" : appearance < wrong ? "partial" : "weak";
  nb.json()["outcome"] = {{"appearance_moves_prediction_less_than_wrong_action", appearance < wrong},
                          {"wrong_action_above_one", mean["ratios"]["wrong_action"].get<double>() > 1.0},
                          {"level", level},
                          {"rule", "strong: sensitivity.appearance < 0.25 sensitivity.wrong_action; partial: < it; "
                                   "weak: otherwise"}};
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
