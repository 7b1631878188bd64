// hpn flow physics | adapt: flow experiments (b) and (c) of PROTOCOL §5.
#include <cstdio>

#include "flow_commands.h"
#include "flow_flags.h"
#include "hpn/dataset_io.h"
#include "hpn/report.h"
#include "hpn/studies/flow_studies.h"
#include "options.h"
#include "progress_bars.h"

namespace hpn::cli {

int RunFlowPhysics(const Args& args) {
  const std::string command = "flow physics";
  std::string data_path, hidden, seeds_text, out;
  double test_fraction = 0.25;
  models::PhysicsFlowOptions physics;
  po::options_description options("options");
  options.add_options()
      ("data", po::value(&data_path)->required(), "dataset (.h5/.csv); its episodes are split into train and test")
      ("test-fraction", po::value(&test_fraction)->default_value(test_fraction), "share of episodes held out")
      ("hidden", po::value(&hidden)->default_value("128,128"), "hidden widths of the velocity field");
  FlowTrainingFlags().Add(options);
  options.add_options()
      ("seeds", po::value(&seeds_text)->default_value("0,1,2"), "comma list of seeds (split, weights, draws)")
      ("out", po::value(&out)->required(), "report to write (JSON)")
      ("quiet,q", "no progress bar");
  po::variables_map values;
  if (!ParseOptions(command, "--data D [options] --out R", args, options, values)) return 0;
  const bool quiet = values.count("quiet") > 0;
  physics.hidden = ParseWidths(command, "hidden", hidden);
  physics.training = FlowTrainingFlags::Apply(command, values, physics.training);
  const std::vector<uint64_t> seeds = ParseSeeds(command, seeds_text);
  const Dataset data = ReadDataset(data_path);
  ProgressBars bars(!quiet);
  nlohmann::json report = studies::FlowPhysicsOverSeeds(data, physics, test_fraction, seeds, bars.Context(command));
  report["config"]["data"] = data_path;
  WriteJsonReport(report, out);
  if (!quiet) {
    std::printf("physics flow: CFM loss true %.5f vs shuffled actions %.5f: ratio %.1fx (std %.1f); wrote %s\n",
                report["cfm_loss"]["true"].get<double>(), report["cfm_loss"]["shuffled"].get<double>(),
                report["ratios"]["cfm_shuffle"].get<double>(), report["std"]["ratios"]["cfm_shuffle"].get<double>(),
                out.c_str());
  }
  return 0;
}

int RunFlowAdapt(const Args& args) {
  const std::string command = "flow adapt";
  std::string data_path, hidden, shots_text, seeds_text, out;
  int operator_id = 0;
  models::PhysicsFlowOptions physics;
  inference::FlowAdaptationOptions adaptation;
  po::options_description options("options");
  options.add_options()
      ("data", po::value(&data_path)->required(), "dataset (.h5/.csv)")
      ("operator", po::value(&operator_id)->default_value(operator_id), "held-out operator K")
      ("shots", po::value(&shots_text)->default_value("5,10,20,50,100"), "comma list of budgets N")
      ("hidden", po::value(&hidden)->default_value("128,128"), "hidden widths of the physics flow");
  FlowTrainingFlags().Add(options);
  options.add_options()
      ("interface-iterations", po::value(&adaptation.interface_iterations)->default_value(adaptation.interface_iterations),
       "Adam steps on g through the frozen flow")
      ("scratch-iterations", po::value(&adaptation.scratch.training.iterations)
           ->default_value(adaptation.scratch.training.iterations), "iterations of the scratch flow on the shots")
      ("action-weight", po::value(&adaptation.interface.action_weight)->default_value(adaptation.interface.action_weight),
       "weight of g's recorded-action term")
      ("heldout", po::value(&adaptation.max_heldout)->default_value(adaptation.max_heldout), "held-out transitions scored")
      ("seeds", po::value(&seeds_text)->default_value("0,1,2"), "comma list of seeds")
      ("out", po::value(&out)->required(), "report to write (JSON)")
      ("quiet,q", "no progress bar");
  po::variables_map values;
  if (!ParseOptions(command, "--data D --operator K [options] --out R", args, options, values)) return 0;
  const bool quiet = values.count("quiet") > 0;
  physics.hidden = ParseWidths(command, "hidden", hidden);
  physics.training = FlowTrainingFlags::Apply(command, values, physics.training);
  const std::vector<int> shots = ParseWidths(command, "shots", shots_text);
  const std::vector<uint64_t> seeds = ParseSeeds(command, seeds_text);
  try {
    adaptation.path_sigma = physics.training.sigma;
    adaptation.Validate();
  } catch (const std::exception& e) {
    throw UsageError{command, e.what()};
  }
  const Dataset data = ReadDataset(data_path);
  if (operator_id < 0 || operator_id >= data.metadata.num_operators()) {
    throw UsageError{command, "--operator " + std::to_string(operator_id) + " is not an operator of " + data_path};
  }
  ProgressBars bars(!quiet);
  nlohmann::json report =
      studies::FlowAdaptationOverSeeds(data, operator_id, shots, physics, adaptation, seeds, bars.Context(command));
  report["config"]["data"] = data_path;
  WriteJsonReport(report, out);
  if (!quiet) {
    std::printf("held-out operator %d: log p(z' | z, u) and next-state MSE (mean over seeds)\n", operator_id);
    std::printf("  true actions: %.3f, %.3e\n", report["true_actions"]["heldout_log_density"].get<double>(),
                report["true_actions"]["next_state_mse"].get<double>());
    for (int n : shots) {
      const nlohmann::json& r = report["shots"][std::to_string(n)];
      std::printf("  N = %3d   freeze + g: %8.3f, %.3e   scratch: %8.3f, %.3e\n", n,
                  r["freeze"]["heldout_log_density"].get<double>(), r["freeze"]["next_state_mse"].get<double>(),
                  r["scratch"]["heldout_log_density"].get<double>(), r["scratch"]["next_state_mse"].get<double>());
    }
    std::printf("wrote %s\n", out.c_str());
  }
  return 0;
}

}  // namespace hpn::cli
