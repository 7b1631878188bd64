// %% [markdown]
// # The stack kernel: one-step ratios, predictive spread, low-shot adaptation
//
// docs/method.md §6 (stack). On the MuJoCo stack world, the physics f is trained on the
// train episodes of every operator and read on the test episodes: (a) the one-step
// mix / true and shuffle / true ratios (paper StackCube ~10.4x); (b) the predictive
// spread of f's predictive distribution at fixed states under a habit mixture of actions,
// the true action with noise, and a = 0 (paper: action-conditioned branching, idle
// concentrated; DROID 0.28 / 0.02 / 6e-4), on stack and on arm7; (c) freeze + g against
// finetune and scratch on N transitions of a held-out operator (f* without it): one-step
// and H = 5 rollout error (paper StackCube N = 16: 0.00089 / 0.00115 / 0.00169).
// Mean +/- std over pipeline seeds S, S+1, S+2 (world, split, f, shots, g; S = --seed, 0 by default).
//
// Run: `stack_kernel [--quick] [--seed S] [--out DIR]`.

// %%
#include "hpn/studies/outcomes.h"
#include "hpn/studies/stack_studies.h"
#include "notebook.h"

namespace {

using hpn::inference::PredictiveSpread;
using hpn::notebook::Format;
using hpn::notebook::FormatMeanStd;
using hpn::studies::StackKernelRun;

}  // namespace

HPN_NOTEBOOK("stack_kernel",
             "# The stack kernel\n\nOne-step ratios and predictive spread of f on the MuJoCo stack world, and "
             "freeze + g vs finetune vs scratch over the adaptation budget (docs/method.md §6); mean +/- std over "
             "pipeline seeds S, S+1, S+2 (S = --seed).") {
  nb.TakesNoWorld("the stack world beside arm7");

  // %% [markdown]
  // ## 1. Worlds, f, and the adaptation sweep

  // %%
  hpn::studies::StackKernelStudyOptions options;
  const uint64_t first = nb.seed();
  options.seeds = {first, first + 1, first + 2};
  if (nb.quick()) {
    options.stack = hpn::studies::QuickStackStudyWorld();
    options.arm7 = hpn::studies::StudyWorldOptions::Quick();
    options.seeds = {first, first + 1};
    options.budgets = {16, 64};
    options.adaptation.train.epochs = 100;
  }
  const hpn::studies::StackKernelStudy study = hpn::studies::RunStackKernelStudy(options, nb.context());
  nb.Record(study.report);
  const auto figure = [&study](auto read) { return study.Summary(read); };

  // %% [markdown]
  // ## 2. One-step ratios and predictive spread

  // %%
  nb.Table({"one-step ratio", "stack", "paper (StackCube)"},
           {{"mix / true", FormatMeanStd(figure([](const StackKernelRun& r) { return r.stack.mix_ratio; })), "~10.4"},
            {"shuffle / true", FormatMeanStd(figure([](const StackKernelRun& r) { return r.stack.shuffle_ratio; })),
             "-"}});
  const std::vector<std::pair<std::string, double PredictiveSpread::*>> conditions = {
      {"habit_mixture", &PredictiveSpread::habit_mixture},
      {"true_action", &PredictiveSpread::true_action},
      {"idle", &PredictiveSpread::idle}};
  std::vector<std::vector<std::string>> spread_rows;
  std::vector<std::string> labels;
  std::vector<double> stack_values, stack_errors;
  const std::vector<std::string> paper = {"0.28", "0.02", "6e-4"};
  for (size_t i = 0; i < conditions.size(); ++i) {
    const auto c = conditions[i].second;
    const hpn::MeanAndStd stack = figure([c](const StackKernelRun& r) { return r.stack.predictive_spread.*c; });
    const hpn::MeanAndStd arm7 = figure([c](const StackKernelRun& r) { return r.arm7_spread.*c; });
    spread_rows.push_back({conditions[i].first, FormatMeanStd(stack), FormatMeanStd(arm7), paper[i]});
    labels.push_back(conditions[i].first);
    stack_values.push_back(stack.mean);
    stack_errors.push_back(hpn::notebook::ErrorBar(stack));
  }
  nb.Markdown("Predictive spread: mean over fixed test states of the variance of f's predictive distribution "
              "N(f(z, a), S_f) over the joint positions (rad^2), with a drawn from each condition.");
  nb.Table({"condition", "stack", "arm7", "paper (DROID)"}, spread_rows);
  nb.BarPlot("predictive_spread.svg", "Predictive spread of f on stack", "joint variance (rad^2)", labels,
             stack_values, stack_errors, true);

  // %% [markdown]
  // ## 3. Freeze + g, finetune, scratch over N

  // %%
  std::vector<std::string> regimes;
  for (const hpn::models::AdaptationRegime r : options.regimes) regimes.push_back(hpn::models::ToString(r));
  std::vector<hpn::notebook::Series> one_step, rollout;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::vector<double>> csv;
  for (const std::string& regime : regimes) {
    hpn::notebook::Series a{regime, {}, {}, {}}, b{regime, {}, {}, {}};
    for (const int n : options.budgets) {
      const std::string key = std::to_string(n);
      const hpn::MeanAndStd step = figure([&](const StackKernelRun& r) { return r.one_step_mse.at(regime).at(key); });
      const hpn::MeanAndStd horizon = figure([&](const StackKernelRun& r) { return r.rollout_mse.at(regime).at(key); });
      a.x.push_back(n);
      a.y.push_back(step.mean);
      a.err.push_back(step.std);
      b.x.push_back(n);
      b.y.push_back(horizon.mean);
      b.err.push_back(horizon.std);
      csv.push_back({static_cast<double>(&regime - regimes.data()), static_cast<double>(n), a.y.back(), a.err.back(),
                     b.y.back(), b.err.back()});
    }
    one_step.push_back(a);
    rollout.push_back(b);
  }
  for (size_t i = 0; i < options.budgets.size(); ++i) {
    std::vector<std::string> row = {std::to_string(options.budgets[i])};
    for (size_t g = 0; g < regimes.size(); ++g) row.push_back(FormatMeanStd(one_step[g].y[i], one_step[g].err[i]));
    for (size_t g = 0; g < regimes.size(); ++g) row.push_back(FormatMeanStd(rollout[g].y[i], rollout[g].err[i]));
    rows.push_back(row);
  }
  nb.Table({"N", "one-step freeze", "finetune", "scratch", "H=5 freeze", "finetune", "scratch"}, rows);
  nb.LinePlot("one_step.svg", "One-step error of f(z, g(z, u)) on the held-out operator", "adaptation transitions N",
              "held-out MSE", one_step, true, true);
  nb.LinePlot("rollout.svg", "H = 5 rollout error on the held-out operator", "adaptation transitions N",
              "MSE at H = 5", rollout, true, true);
  nb.Csv("n_sweep.csv", {"regime (0 freeze, 1 finetune, 2 scratch)", "N", "one_step", "one_step_std", "rollout", "rollout_std"},
         csv);

  // %% [markdown]
  // ## 4. What it says

  // %%
  const hpn::studies::StackKernelChecks checks = hpn::studies::CheckStackKernel(study, options.budgets[0]);
  const double mix = checks.mix_ratio;
  const bool branching = checks.branching_ordered;
  const bool freeze_low = checks.freeze_at_most_scratch_lowest_n;
  const bool freeze_rollout_low = checks.freeze_rollout_at_most_scratch_lowest_n;
  const bool freeze_below_finetune = checks.freeze_at_most_finetune_lowest_n;
  nb.json()["outcome"] = {{"action_sensitive", checks.action_sensitive}, {"branching_ordered", branching},
                          {"freeze_at_most_scratch_lowest_n", freeze_low},
                          {"freeze_at_most_finetune_lowest_n", freeze_below_finetune},
                          {"freeze_rollout_at_most_scratch_lowest_n", freeze_rollout_low}};
  nb.Markdown("**Outcome.** f's mix / true ratio is " + Format(mix, 3) + "x (paper ~10.4x): " +
              (checks.action_sensitive ? "the kernel's next state depends on the action." : "the kernel barely reads the action.") +
              " The predictive spread is " + (branching ? "ordered as the paper's: habit mixture > true action + noise > idle." :
              "not ordered as the paper's (habit mixture > true action > idle).") + " At N = " +
              std::to_string(options.budgets[0]) + " freeze + g's one-step error is " + Format(one_step[0].y[0], 3) +
              " against scratch's " + Format(one_step[2].y[0], 3) + (freeze_low ? " (freeze ahead, as the paper)" :
              " (scratch ahead, against the paper)") + ", and at H = 5 " + Format(rollout[0].y[0], 3) + " against " +
              Format(rollout[2].y[0], 3) + (freeze_rollout_low ? " (freeze ahead)." : " (scratch ahead, against the paper).") +
              " Finetune's one-step error at that N is " + Format(one_step[1].y[0], 3) +
              (freeze_below_finetune ? ": freeze matches or beats it, as in the paper (0.00089 against 0.00115)."
                                     : ": finetune beats freeze here, the opposite of the paper's 0.00089 against 0.00115 "
                                       "(a free f also absorbs the held-out operator's habit)."));
}
