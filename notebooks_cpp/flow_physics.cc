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
  const nlohmann::json shuffle = hpn::studies::FlowPhysicsOverSeeds(w.data, physics, 0.25, seeds, nb.context());
  nb.json()["cfm_loss"] = shuffle["cfm_loss"];
  nb.json()["ratios"] = shuffle["ratios"];
  nb.json()["std"]["ratios"] = shuffle["std"]["ratios"];
  nb.json()["shuffle_per_seed"] = shuffle["per_seed"];
  const double ratio = shuffle["ratios"]["cfm_shuffle"].get<double>();
  nb.Table({"", "CFM loss", "paper"},
           {{"true actions", hpn::notebook::Format(shuffle["cfm_loss"]["true"].get<double>()), ""},
            {"shuffled actions", hpn::notebook::Format(shuffle["cfm_loss"]["shuffled"].get<double>()), ""},
            {"ratio", hpn::notebook::FormatMeanStd(ratio, shuffle["std"]["ratios"]["cfm_shuffle"].get<double>()) + "x",
             "~60x"}});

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
  const nlohmann::json adapted =
      hpn::studies::FlowAdaptationOverSeeds(w.data, kHeldOut, budgets, physics, adaptation, seeds, nb.context());
  nb.json()["true_actions"] = adapted["true_actions"];
  nb.json()["shots"] = adapted["shots"];
  nb.json()["std"]["shots"] = adapted["std"]["shots"];
  std::vector<hpn::notebook::Series> mse_curves, density_curves;
  for (const std::string regime : {"freeze", "scratch"}) {
    hpn::notebook::Series mse{regime == "freeze" ? "freeze + g" : "scratch (z, u)", {}, {}, {}}, density = mse;
    for (int n : budgets) {
      const nlohmann::json& mean = adapted["shots"][std::to_string(n)][regime];
      const nlohmann::json& std = adapted["std"]["shots"][std::to_string(n)][regime];
      mse.x.push_back(n);
      mse.y.push_back(mean["next_state_mse"].get<double>());
      mse.err.push_back(std["next_state_mse"].get<double>());
      density.x.push_back(n);
      density.y.push_back(mean["heldout_log_density"].get<double>());
      density.err.push_back(std["heldout_log_density"].get<double>());
    }
    mse_curves.push_back(mse);
    density_curves.push_back(density);
  }
  nb.json()["config"] = {{"world", w.config}, {"flow_physics", shuffle["config"]}, {"flow_adapt", adapted["config"]}};

  // %% [markdown]
  // ## 3. Figures and what they say

  // %%
  std::vector<std::vector<std::string>> rows;
  int freeze_better_mse = 0, freeze_better_density = 0;
  for (size_t i = 0; i < budgets.size(); ++i) {
    freeze_better_mse += mse_curves[0].y[i] < mse_curves[1].y[i];
    freeze_better_density += density_curves[0].y[i] > density_curves[1].y[i];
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
  const int total = static_cast<int>(budgets.size());
  nb.json()["outcome"] = {{"cfm_shuffle_ratio_above_one", ratio > 1.0},
                          {"freeze_better_next_state_at", freeze_better_mse},
                          {"freeze_better_log_density_at", freeze_better_density},
                          {"budgets", total}};
  const std::string shuffle_level = hpn::studies::FlowPhysicsShuffleOutcome(nb.json()).level;
  const std::string adaptation_level = hpn::studies::FlowPhysicsAdaptationOutcome(nb.json()).level;
  nb.json()["outcome"]["level"] = shuffle_level;
  nb.json()["outcome"]["adaptation_level"] = adaptation_level;
  nb.Markdown("**Outcome.** (b) " + shuffle_level +
              ": the physics flow's loss rises " + hpn::notebook::Format(ratio, 3) +
              "x when the actions are shuffled (paper ~60x). (c) " +
              adaptation_level + ": freeze + g predicts the next state better than "
              "the scratch flow at " + std::to_string(freeze_better_mse) + " of " + std::to_string(total) +
              " budgets and has the higher held-out log-density at " + std::to_string(freeze_better_density) +
              (freeze_better_density < total
                   ? ": where it loses, the frozen physics flow is sharp, so g's action errors land in its tails, while "
                     "the scratch flow stays broad. Marginalising over g's uncertainty is the missing piece."
                   : "."));
}
