// %% [markdown]
// # Stacked success in closed loop
//
// docs/method.md §6 (stack). f is trained on the stack corpus; the thin interface g:
// [z; u] -> a is adapted on N = 128 demonstration episodes (fresh episodes of the same
// world's operators) under freeze (f fixed), finetune and scratch, and by behaviour
// cloning alone (clone: f not read), at the same number of Adam steps; then g runs the arm
// in closed loop, the world's commander giving u from the state, over 40 evaluation
// episodes. Beside it the demos recording a x 2 (the corrupted variant) and the
// privileged ceiling: the scripted operators themselves on the same episodes. Paper (StackCube, 8 seeds): freeze + g 0.22 +/- 0.09 against
// scratch 0.10 +/- 0.07, better on 7/8; a x 2: 0.24 against 0.13; ceiling 0.80.
// Mean +/- std over pipeline seeds S to S+3 (S = --seed, 0 by default).
//
// Run: `stack_closed_loop [--quick] [--seed S] [--out DIR]`.

// %%
#include <cmath>
#include <map>

#include "hpn/models/stack/stack_task.h"
#include "hpn/studies/outcomes.h"
#include "hpn/studies/stack_studies.h"
#include "notebook.h"

namespace {

using hpn::notebook::Format;
using hpn::notebook::FormatMeanStd;
using hpn::studies::StackClosedLoopRun;

}  // namespace

HPN_NOTEBOOK("stack_closed_loop",
             "# Stacked success in closed loop\n\nSuccess of g adapted on N demonstration episodes under each regime, "
             "clean and a x 2, against the scripted ceiling (docs/method.md §6); mean +/- std over pipeline seeds.") {
  nb.TakesNoWorld("the stack world's closed loop");

  // %% [markdown]
  // ## 1. Worlds, f, demonstrations, adaptation and closed-loop episodes

  // %%
  hpn::studies::StackClosedLoopStudyOptions options;
  const uint64_t first = nb.seed();
  options.seeds = {first, first + 1, first + 2, first + 3};
  if (nb.quick()) {
    options.stack = hpn::studies::QuickStackStudyWorld();
    options.seeds = {first, first + 1};
    options.demonstrations = 6;
    options.evaluation_episodes = 4;
    options.adaptation_steps = 200;
  }
  const hpn::studies::StackClosedLoopStudy study = hpn::studies::RunStackClosedLoopStudy(options, nb.context());
  nb.Record(study.report);
  nb.Markdown("N = " + std::to_string(options.demonstrations) + " demonstration episodes (" +
              std::to_string(options.demonstrations * options.stack.MakeWorld()->sizes().steps_per_episode) + " transitions), " +
              std::to_string(options.adaptation_steps) + " Adam steps per regime, " +
              std::to_string(options.evaluation_episodes) + " evaluation episodes per seed, " +
              std::to_string(options.seeds.size()) + " seeds.");

  // %% [markdown]
  // ## 2. Success per regime

  // %%
  std::vector<std::string> regimes;
  for (const auto regime : options.regimes) regimes.push_back(hpn::models::ToString(regime));
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> labels;
  std::vector<double> values, errors;
  const auto success = [&study](const char* variant, const std::string& regime) {
    return study.Summary([=](const StackClosedLoopRun& r) { return r.regimes.at(variant).at(regime).success_rate; });
  };
  for (const char* variant : {hpn::studies::ClosedLoopVariant(false), hpn::studies::ClosedLoopVariant(true)}) {
    for (const std::string& regime : regimes) {
      const hpn::MeanAndStd rate = success(variant, regime);
      rows.push_back({variant, regime, FormatMeanStd(rate), FormatMeanStd(study.Summary([=](const StackClosedLoopRun& r) {
                        return r.regimes.at(variant).at(regime).heldout_mse;
                      }))});
      labels.push_back(regime + (std::string(variant) == hpn::studies::ClosedLoopVariant(true) ? std::string(" ") + variant : ""));
      values.push_back(rate.mean);
      errors.push_back(hpn::notebook::ErrorBar(rate));
    }
  }
  const hpn::MeanAndStd ceiling = study.Summary([](const StackClosedLoopRun& r) { return r.ceiling.success_rate; });
  rows.push_back({"-", "ceiling (scripted)", FormatMeanStd(ceiling), "-"});
  labels.push_back("ceiling");
  values.push_back(ceiling.mean);
  errors.push_back(hpn::notebook::ErrorBar(ceiling));
  nb.Table({"demos", "controller", "stacked success", "one-step MSE f(z, g(z, u))"}, rows);
  // Where the episodes end: the phase the commander had reached at the last step.
  std::vector<std::vector<std::string>> phases;
  for (const std::string& regime : regimes) {
    std::map<std::string, int> count;
    for (const StackClosedLoopRun& run : study.runs) {
      for (const hpn::studies::ClosedLoopEpisode& e : run.regimes.at(hpn::studies::ClosedLoopVariant(false)).at(regime).records) ++count[e.final_phase];
    }
    std::vector<std::string> row = {regime};
    for (int p = 0; p < hpn::models::kNumStackPhases; ++p) {
      row.push_back(std::to_string(count[hpn::models::ToString(static_cast<hpn::models::StackPhase>(p))]));
    }
    phases.push_back(row);
  }
  nb.Markdown("Where the clean-demo episodes end (the commander's phase at the last step, episodes over all seeds):");
  std::vector<std::string> header = {"regime"};
  for (int p = 0; p < hpn::models::kNumStackPhases; ++p) header.push_back(hpn::models::ToString(static_cast<hpn::models::StackPhase>(p)));
  nb.Table(header, phases);
  nb.BarPlot("success.svg", "Stacked success in closed loop", "success rate", labels, values, errors);

  // %% [markdown]
  // ## 3. What it says

  // %%
  const hpn::studies::StackClosedLoopFigures f = hpn::studies::ReadStackClosedLoop(study);
  const std::string level = hpn::studies::StackClosedLoopOutcome(f).level;
  nb.json()["outcome"] = {{"level", level},
                          {"freeze_above_scratch", f.freeze_above_scratch()},
                          {"freeze_above_scratch_ax2", f.freeze_above_scratch_ax2()},
                          {"wins", f.wins},
                          {"wins_ax2", f.wins_ax2},
                          {"freeze_above_clone", f.freeze_above_clone()}};
  const std::string seeds = std::to_string(f.seeds);
  const char* direction = f.freeze_above_scratch() ? " (the paper's direction: 0.22 against 0.10, 7/8)"
                          : f.freeze == f.scratch ? " (a tie; the paper has 0.22 against 0.10)"
                                                  : " (the opposite of the paper's 0.22 against 0.10)";
  nb.Markdown("**Outcome (" + level + ").** Freeze + g stacks in " + Format(f.freeze, 3) +
              " of the episodes against scratch's " + Format(f.scratch, 3) + ", higher on " + std::to_string(f.wins) +
              " of " + seeds + " seeds" + direction + "; with a x 2 demos " + Format(f.freeze_ax2, 3) + " against " +
              Format(f.scratch_ax2, 3) + " (" + std::to_string(f.wins_ax2) + " of " + seeds + ")." +
              (f.clone ? " Behaviour cloning alone, which never reads f, stacks in " + Format(*f.clone, 3) +
                             (f.freeze_above_clone() ? ": the physics term helps freeze + g beyond cloning."
                                                  : ": fitting g through f does not beat plain cloning here.")
                       : std::string()) +
              " The scripted operators, which read the state with privilege, stack in " + Format(ceiling.mean, 3) +
              ": the gap to them is what g does not learn from the demonstrations.");
}
