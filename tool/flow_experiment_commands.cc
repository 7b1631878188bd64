// hpn flow physics | adapt: flow experiments (b) and (c) of docs/method.md §5.
#include <cstdio>

#include "flow_commands.h"
#include "flow_flags.h"
#include "hpn/dataset_io.h"
#include "hpn/report.h"
#include "hpn/studies/flow_studies.h"
#include "model_flags.h"
#include "hpn/studies/progress_bars.h"

namespace hpn::cli {

int RunFlowPhysics(const Args& args) {
  std::string data_path, hidden = "128,128", out;
  double test_fraction = 0.25;
  models::PhysicsFlowOptions physics;
  FlowTrainingFlags training;
  SeedsFlags seeds_flags("0,1,2");
  Flags flags("flow physics", "--data D [options] --out R");
  flags.Required("data", &data_path, "dataset (.h5/.csv); its episodes are split into train and test")
      .Add("test-fraction", &test_fraction, "share of episodes held out")
      .Add("hidden", &hidden, "hidden widths of the velocity field");
  training.Add(flags);
  flags.Required("out", &out, "report to write (JSON; - for standard output)").Switch("quiet,q", "no progress bar");
  seeds_flags.Add(flags, " (split, weights, draws)");
  if (!flags.Parse(args)) return 0;
  const bool quiet = flags.Given("quiet");
  physics.hidden = ParseWidths(flags, "hidden", hidden);
  physics.training = training.Apply(flags, physics.training);
  const std::vector<uint64_t> seeds = seeds_flags.Seeds(flags);
  if (!(test_fraction > 0.0 && test_fraction < 1.0)) {
    flags.Fail("--test-fraction is " + hpn::internal::FormatValue(test_fraction) + ", but must be in (0, 1)");
  }
  flags.CheckOutput("out", out);
  const Dataset data = ReadDatasetFlag(flags, "data", data_path);
  studies::ProgressBars bars(!quiet);
  studies::SeededRuns<studies::FlowPhysicsRun> study =
      studies::FlowPhysicsOverSeeds(data, physics, test_fraction, seeds, bars.Context("flow physics"));
  study.report["config"]["data"] = data_path;
  WriteJsonReport(study.report, out);
  if (!quiet) {
    using studies::FlowPhysicsRun;
    const MeanAndStd ratio = study.Summary(&FlowPhysicsRun::cfm_shuffle);
    std::fprintf(Flags::SummaryStream(out),
                 "physics flow: CFM loss true %s vs shuffled actions %s: ratio %sx (std %s); wrote %s\n",
                 Figure(study.Mean(&FlowPhysicsRun::loss_true), "%.5f").c_str(),
                 Figure(study.Mean(&FlowPhysicsRun::loss_shuffled), "%.5f").c_str(), Figure(ratio.mean, "%.1f").c_str(),
                 Figure(ratio.std, "%.1f").c_str(), out.c_str());
  }
  return 0;
}

int RunFlowAdapt(const Args& args) {
  std::string data_path, hidden = "128,128", shots_text = "5,10,20,50,100", out;
  int operator_id = 0;
  models::PhysicsFlowOptions physics;
  studies::FlowAdaptationOptions adaptation;
  FlowTrainingFlags training;
  SeedsFlags seeds_flags("0,1,2");
  Flags flags("flow adapt", "--data D --operator K [options] --out R");
  flags.Required("data", &data_path, "dataset (.h5/.csv)")
      .Add("operator", &operator_id, "held-out operator K")
      .Add("shots", &shots_text, "comma list of budgets N")
      .Add("hidden", &hidden, "hidden widths of the physics flow");
  training.Add(flags);
  flags.Add("interface-iterations", &adaptation.interface_iterations, "Adam steps on g through the frozen flow")
      .Add("scratch-iterations", &adaptation.scratch.training.iterations, "iterations of the scratch flow on the shots")
      .Add("action-weight", &adaptation.interface.action_weight, "weight of g's recorded-action term")
      .Add("heldout", &adaptation.max_heldout, "held-out transitions scored", "max_heldout")
      .Required("out", &out, "report to write (JSON; - for standard output)")
      .Switch("quiet,q", "no progress bar");
  seeds_flags.Add(flags);
  if (!flags.Parse(args)) return 0;
  const bool quiet = flags.Given("quiet");
  physics.hidden = ParseWidths(flags, "hidden", hidden);
  physics.training = training.Apply(flags, physics.training);
  const std::vector<int> shots = ParseWidths(flags, "shots", shots_text);
  const std::vector<uint64_t> seeds = seeds_flags.Seeds(flags);
  if (adaptation.scratch.training.iterations < 1) {
    flags.Fail("--scratch-iterations is " + std::to_string(adaptation.scratch.training.iterations) +
               ", but must be positive.");
  }
  flags.Check([&] {
    adaptation.path_sigma = physics.training.sigma;
    adaptation.Validate();
  });
  flags.CheckOutput("out", out);
  const Dataset data = ReadDatasetFlag(flags, "data", data_path);
  if (operator_id < 0 || operator_id >= data.metadata.num_operators()) {
    flags.Fail("--operator " + std::to_string(operator_id) + " is not an operator of --data (it has " +
               std::to_string(data.metadata.num_operators()) + ")");
  }
  studies::ProgressBars bars(!quiet);
  studies::SeededRuns<studies::FlowAdaptationRun> study = flags.Check([&] {
    return studies::FlowAdaptationOverSeeds(data, operator_id, shots, physics, adaptation, seeds,
                                            bars.Context("flow adapt"));
  });
  study.report["config"]["data"] = data_path;
  WriteJsonReport(study.report, out);
  if (!quiet) {
    using studies::FlowAdaptationResult, studies::FlowAdaptationRun;
    using models::AdaptationRegime;
    // The mean over seeds of one figure of one budget's regime.
    const auto mean = [&study](int n, AdaptationRegime regime, double FlowAdaptationResult::*figure) {
      return study.Mean([&](const FlowAdaptationRun& r) { return r.At(n, regime).*figure; });
    };
    const auto reference = [&study](double FlowAdaptationResult::*figure) {
      return study.Mean([&](const FlowAdaptationRun& r) { return r.true_actions.*figure; });
    };
    std::FILE* summary = Flags::SummaryStream(out);
    std::fprintf(summary, "held-out operator %d: log p(z' | z, u) and next-state MSE (mean over seeds)\n", operator_id);
    std::fprintf(summary, "  true actions: %s, %s\n", Figure(reference(&FlowAdaptationResult::heldout_log_density)).c_str(),
                 Figure(reference(&FlowAdaptationResult::next_state_mse), "%.3e").c_str());
    for (int n : shots) {
      std::fprintf(summary, "  N = %3d   freeze + g: %8s, %s   scratch: %8s, %s\n", n,
                   Figure(mean(n, AdaptationRegime::kFreeze, &FlowAdaptationResult::heldout_log_density)).c_str(),
                   Figure(mean(n, AdaptationRegime::kFreeze, &FlowAdaptationResult::next_state_mse), "%.3e").c_str(),
                   Figure(mean(n, AdaptationRegime::kScratch, &FlowAdaptationResult::heldout_log_density)).c_str(),
                   Figure(mean(n, AdaptationRegime::kScratch, &FlowAdaptationResult::next_state_mse), "%.3e").c_str());
    }
    std::fprintf(summary, "wrote %s\n", out.c_str());
  }
  return 0;
}

}  // namespace hpn::cli
