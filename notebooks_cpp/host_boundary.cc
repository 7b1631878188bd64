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
#include <cmath>
#include <utility>

#include "hpn/studies/host_boundary_study.h"
#include "hpn/studies/outcomes.h"
#include "notebook.h"

namespace {

using hpn::notebook::Format;
using hpn::notebook::FormatMeanStd;
using hpn::studies::HostBoundaryRun;
using hpn::studies::HostController;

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
  const hpn::studies::HostBoundaryStudy study = hpn::studies::RunHostBoundaryStudy(options, nb.context());
  nb.Record(study.report);
  nb.Markdown(std::to_string(options.demonstrations) + " demonstration episodes, " +
              std::to_string(options.adaptation_steps) + " Adam steps for each g, " +
              std::to_string(options.evaluation_episodes) + " closed-loop episodes per controller and seed, " +
              std::to_string(options.seeds.size()) + " seeds; the planner's solve takes at most " +
              std::to_string(options.planner_iterations) + " iterations.");

  // %% [markdown]
  // ## 2. Intact against scrambled f

  // %%
  constexpr auto controllers = HostBoundaryRun::Controllers();
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> labels;
  std::vector<double> values, errors;
  for (const auto& [name, member] : controllers) {
    const auto figure = [&study, member](auto read) {
      return study.Summary([member, read](const HostBoundaryRun& r) { return read(r.*member); });
    };
    const auto intact = figure([](const HostController& c) { return c.intact.tracking_error; });
    const auto scrambled = figure([](const HostController& c) { return c.scrambled.tracking_error; });
    rows.push_back({name, FormatMeanStd(intact), FormatMeanStd(scrambled),
                    FormatMeanStd(figure([](const HostController& c) { return c.tracking_ratio; })),
                    FormatMeanStd(figure([](const HostController& c) { return c.intact.success_rate; })),
                    FormatMeanStd(figure([](const HostController& c) { return c.scrambled.success_rate; }))});
    for (const auto& [label, error] : {std::pair{"intact", intact}, std::pair{"scrambled", scrambled}}) {
      labels.push_back(std::string(name) + " " + label);
      values.push_back(error.mean);
      errors.push_back(hpn::notebook::ErrorBar(error));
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
  const hpn::studies::HostBoundaryFigures f = hpn::studies::ReadHostBoundary(study);
  const std::string level = hpn::studies::HostBoundaryOutcome(f).level;
  nb.json()["outcome"] = {{"level", level},
                          {"clone_unchanged", f.clone_unchanged()},
                          {"freeze_g_degrades", f.freeze_g_degrades()},
                          {"planner_degrades", f.planner_degrades()}};
  nb.Markdown("**Outcome (" + level + ").** Scrambling f multiplies the tracking error by " + Format(f.clone, 3) +
              " for the cloned g (it never reads f" +
              (f.clone_unchanged() ? ": the same actions, bit for bit)" : ", yet it moved: a bug)") + ", by " +
              Format(f.freeze_g, 3) + " for freeze + g and by " + Format(f.planner, 3) + " for the planner" +
              (level == "strong" ? ": the hosts that consume the dynamics depend on them, as the paper argues."
                                 : ": not every host that reads f degraded."));
}
