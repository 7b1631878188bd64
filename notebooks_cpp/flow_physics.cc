// %% [markdown]
// # The physics flow: conditional on the action, and adapted through a thin g
//
// docs/method.md §5 (b) and (c). A conditional flow p(z' | z, a) on arm7 (velocity field 128-128
// SELU, I-CFM, sigma 0.01). (b) Its CFM loss on the test episodes with the true actions
// against the same draws with the actions shuffled (paper's toy: ~60x). (c) Trained
// without operator 3, its field is frozen and only a thin g: [z; u] -> a is fitted on N
// shots of operator 3, against a scratch flow p(z' | z, u) trained on the same shots;
// both are scored on operator 3's held-out half by the exact log-density and the error
// of the next state the flow maps the source's mean to.
//
// Run: `flow_physics [--seed S] [--quick] [--out DIR]`.

// %%
#include <map>

#include "hpn/studies/flow_studies.h"
#include "hpn/studies/outcomes.h"
#include "notebook.h"

HPN_NOTEBOOK("flow_physics",
             "# The physics flow\n\n(b) CFM loss with true vs shuffled actions; (c) frozen physics flow + thin g "
             "against a scratch flow on (z, u), held-out operator 3 (docs/method.md §5); mean +/- std over seeds 0, 1, 2.") {

  // %% [markdown]
  // ## 1. (b) True against shuffled actions

  // %%
  constexpr int kHeldOut = 3;
  const hpn::studies::StudyWorld w = hpn::studies::MakeStudyWorld(nb.world_options(), nb.seed(), {false});
  const std::vector<uint64_t> seeds = {nb.seed(), nb.seed() + 1, nb.seed() + 2};
  hpn::models::PhysicsFlowOptions physics;
  if (nb.quick()) {
    physics.hidden = {64, 64};
    physics.training.iterations = 1500;
  }
  using hpn::studies::FlowPhysicsRun;
  const hpn::studies::SeededRuns<FlowPhysicsRun> shuffle =
      hpn::studies::FlowPhysicsOverSeeds(w.data, physics, 0.25, seeds, nb.context());
  nb.json()["cfm_loss"] = shuffle.report["cfm_loss"];
  nb.json()["ratios"] = shuffle.report["ratios"];
  nb.json()["std"]["ratios"] = shuffle.report["std"]["ratios"];
  nb.json()["shuffle_per_seed"] = shuffle.report["per_seed"];
  const hpn::MeanAndStd ratio = shuffle.Summary(&FlowPhysicsRun::cfm_shuffle);
  nb.Table({"", "CFM loss", "paper"},
           {{"true actions", hpn::notebook::Format(shuffle.Mean(&FlowPhysicsRun::loss_true)), ""},
            {"shuffled actions", hpn::notebook::Format(shuffle.Mean(&FlowPhysicsRun::loss_shuffled)), ""},
            {"ratio", hpn::notebook::FormatMeanStd(ratio.mean, ratio.std) + "x", "~60x"}});

  // %% [markdown]
  // ## 2. (c) Frozen physics flow + thin g against a scratch flow

  // %%
  const std::vector<int> budgets = nb.quick() ? std::vector<int>{5, 50} : std::vector<int>{5, 10, 20, 50, 100};
  hpn::studies::FlowAdaptationOptions adaptation;
  if (nb.quick()) {
    adaptation.interface_iterations = 400;
    adaptation.scratch.training.iterations = 600;
    adaptation.max_heldout = 60;
  }
  using hpn::studies::FlowAdaptationResult, hpn::studies::FlowAdaptationRun;
  using hpn::models::AdaptationRegime;
  const hpn::studies::SeededRuns<FlowAdaptationRun> adapted =
      hpn::studies::FlowAdaptationOverSeeds(w.data, kHeldOut, budgets, physics, adaptation, seeds, nb.context());
  nb.json()["true_actions"] = adapted.report["true_actions"];
  nb.json()["shots"] = adapted.report["shots"];
  nb.json()["std"]["shots"] = adapted.report["std"]["shots"];
  std::vector<hpn::notebook::Series> mse_curves, density_curves;
  for (const AdaptationRegime regime : {AdaptationRegime::kFreeze, AdaptationRegime::kScratch}) {
    hpn::notebook::Series mse{regime == AdaptationRegime::kFreeze ? "freeze + g" : "scratch (z, u)", {}, {}, {}},
        density = mse;
    for (int n : budgets) {
      const auto figure = [&](double FlowAdaptationResult::*x) {
        return adapted.Summary([&](const FlowAdaptationRun& r) { return r.At(n, regime).*x; });
      };
      const hpn::MeanAndStd next_state = figure(&FlowAdaptationResult::next_state_mse);
      const hpn::MeanAndStd log_density = figure(&FlowAdaptationResult::heldout_log_density);
      mse.x.push_back(n);
      mse.y.push_back(next_state.mean);
      mse.err.push_back(next_state.std);
      density.x.push_back(n);
      density.y.push_back(log_density.mean);
      density.err.push_back(log_density.std);
    }
    mse_curves.push_back(mse);
    density_curves.push_back(density);
  }
  nb.json()["config"] = {
      {"world", w.config}, {"flow_physics", shuffle.report["config"]}, {"flow_adapt", adapted.report["config"]}};

  // %% [markdown]
  // ## 3. Figures and what they say

  // %%
  std::vector<std::vector<std::string>> rows;
  for (size_t i = 0; i < budgets.size(); ++i) {
    rows.push_back({std::to_string(budgets[i]), hpn::notebook::FormatMeanStd(mse_curves[0].y[i], mse_curves[0].err[i]),
                    hpn::notebook::FormatMeanStd(mse_curves[1].y[i], mse_curves[1].err[i]),
                    hpn::notebook::FormatMeanStd(density_curves[0].y[i], density_curves[0].err[i]),
                    hpn::notebook::FormatMeanStd(density_curves[1].y[i], density_curves[1].err[i])});
  }
  nb.Table({"N", "next-state MSE, freeze + g", "scratch", "log p(z' given z, u), freeze + g", "scratch"}, rows);
  nb.LinePlot("next_state_mse.svg", "Held-out next-state MSE over the shot budget", "shots N", "next-state MSE",
              mse_curves, true, true);
  nb.LinePlot("log_density.svg", "Held-out log-density over the shot budget", "shots N", "mean log p(z' given z, u)",
              density_curves, true, false);
  const hpn::studies::FlowAdaptationFigures figures = hpn::studies::ReadFlowAdaptation(adapted, budgets);
  const int total = figures.budgets, freeze_better_mse = figures.freeze_better_next_state_at,
            freeze_better_density = figures.freeze_better_log_density_at;
  nb.json()["outcome"] = hpn::internal::FieldsToJson(figures);
  nb.json()["outcome"]["cfm_shuffle_ratio_above_one"] = ratio.mean > 1.0;
  const std::string shuffle_level = hpn::studies::FlowPhysicsShuffleOutcome(ratio.mean).level;
  const std::string adaptation_level = hpn::studies::FlowPhysicsAdaptationOutcome(figures).level;
  nb.json()["outcome"]["level"] = shuffle_level;
  nb.json()["outcome"]["adaptation_level"] = adaptation_level;
  nb.Markdown("**Outcome.** (b) " + shuffle_level +
              ": the physics flow's loss rises " + hpn::notebook::Format(ratio.mean, 3) +
              "x when the actions are shuffled (paper ~60x). (c) " +
              adaptation_level + ": freeze + g predicts the next state better than "
              "the scratch flow at " + std::to_string(freeze_better_mse) + " of " + std::to_string(total) +
              " budgets and has the higher held-out log-density at " + std::to_string(freeze_better_density) +
              (freeze_better_density < total
                   ? ": where it loses, the frozen physics flow is sharp, so g's action errors land in its tails, while "
                     "the scratch flow stays broad. Marginalising over g's uncertainty is the missing piece."
                   : "."));
}
