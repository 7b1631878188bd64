// %% [markdown]
// # The host boundary: a host that consumes the dynamics
//
// docs/method.md §6 (stack). Three controllers run the stack world in closed loop, each
// built once with the trained kernel f and once with f's weights permuted: g by
// behaviour cloning on 128 demonstration episodes (never reads f), freeze + g (g fitted
// through f), and a one-step planner through f (the joint velocities minimising
// |grip(f(z, a)) - u_target|^2, by Ceres). The paper's point: the host must consume the
// dynamics; a controller that never reads f is unaffected when f is scrambled, and the
// ones that read it degrade. Read: the tracking error (mean |grip - u_target|, m) and
// stacked success, intact and scrambled; mean +/- std over pipeline seeds.
//
// Run: `host_boundary [--quick] [--seed S] [--out DIR]` (pipeline seeds S, S+1).

// %%
#include "hpn/studies/host_boundary_study.h"
#include "notebook.h"

namespace {

using hpn::notebook::Format;
using hpn::notebook::FormatMeanStd;

}  // namespace

HPN_NOTEBOOK("host_boundary",
             "# The host boundary\n\nClosed-loop tracking error and success of three controllers with the trained "
             "and with a scrambled kernel f (docs/method.md §6); mean +/- std over pipeline seeds.") {
  nb.TakesNoWorld("the stack world's closed loop");

  // %% [markdown]
  // ## 1. World, f and its scrambled twin, the three controllers

  // %%
  hpn::studies::HostBoundaryStudyOptions options;
  options.seeds = {nb.seed(), nb.seed() + 1};
  options.evaluation_episodes = 10;
  if (nb.quick()) {
    options.stack = hpn::studies::QuickStackStudyWorld();
    options.demonstrations = 6;
    options.evaluation_episodes = 2;
    options.adaptation_steps = 200;
    options.stack.world_options["steps_per_episode"] = 80;
  }
  nb.Record(hpn::studies::RunHostBoundaryStudy(options, nb.context()));
  const nlohmann::json& r = nb.json();
  const nlohmann::json& sd = r["std"];
  nb.Markdown(std::to_string(options.demonstrations) + " demonstration episodes, " +
              std::to_string(options.adaptation_steps) + " Adam steps for each g, " +
              std::to_string(options.evaluation_episodes) + " closed-loop episodes per controller and seed, " +
              std::to_string(options.seeds.size()) + " seeds; the planner's solve takes at most " +
              std::to_string(options.planner_iterations) + " iterations.");

  // %% [markdown]
  // ## 2. Intact against scrambled f

  // %%
  const std::vector<std::string> controllers = {"clone", "freeze_g", "planner"};
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> labels;
  std::vector<double> values, errors;
  auto value = [](const nlohmann::json& j) { return j.is_number() ? j.get<double>() : 0.0; };
  for (const std::string& c : controllers) {
    const nlohmann::json& m = r["controllers"][c];
    const nlohmann::json& s = sd["controllers"][c];
    rows.push_back({c, FormatMeanStd(m["intact"]["tracking_error"], s["intact"]["tracking_error"]),
                    FormatMeanStd(m["scrambled"]["tracking_error"], s["scrambled"]["tracking_error"]),
                    FormatMeanStd(m["tracking_ratio"], s["tracking_ratio"]),
                    FormatMeanStd(m["intact"]["success_rate"], s["intact"]["success_rate"]),
                    FormatMeanStd(m["scrambled"]["success_rate"], s["scrambled"]["success_rate"])});
    for (const char* f : {"intact", "scrambled"}) {
      labels.push_back(c + " " + f);
      values.push_back(m[f]["tracking_error"].get<double>());
      errors.push_back(value(s[f]["tracking_error"]));
    }
  }
  nb.Table({"controller", "tracking error, f intact (m)", "f scrambled (m)", "scrambled / intact", "success, intact",
            "success, scrambled"},
           rows);
  nb.BarPlot("tracking_error.svg", "Closed-loop tracking error with the trained and a scrambled f",
             "mean |grip - target| (m)", labels, values, errors, true);

  // %% [markdown]
  // ## 3. What it says

  // %%
  const double clone = r["controllers"]["clone"]["tracking_ratio"].get<double>();
  const double freeze = r["controllers"]["freeze_g"]["tracking_ratio"].get<double>();
  const double planner = r["controllers"]["planner"]["tracking_ratio"].get<double>();
  const bool boundary = clone == 1.0 && freeze > 1.0 && planner > 1.0;
  nb.json()["outcome"] = {{"clone_unchanged", clone == 1.0}, {"freeze_g_degrades", freeze > 1.0},
                          {"planner_degrades", planner > 1.0}};
  nb.Markdown("**Outcome (" + std::string(boundary ? "strong" : "partial") + ").** Scrambling f multiplies the "
              "tracking error by " + Format(clone, 3) + " for the cloned g (it never reads f" +
              (clone == 1.0 ? ": the same actions, bit for bit)" : ", yet it moved: a bug)") + ", by " +
              Format(freeze, 3) + " for freeze + g and by " + Format(planner, 3) + " for the planner" +
              (boundary ? ": the hosts that consume the dynamics depend on them, as the paper argues."
                        : ": not every host that reads f degraded."));
}
