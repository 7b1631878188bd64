// hpn flow physics: flow experiment (b) of PROTOCOL §5.
#include <cstdio>

#include "flow_commands.h"
#include "flow_flags.h"
#include "hpn/dataset_io.h"
#include "hpn/models/physics_flow.h"
#include "hpn/progress.h"
#include "hpn/report.h"
#include "hpn/split.h"
#include "hpn/version.h"
#include "options.h"
#include "scoring.h"
#include "seeded_report.h"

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
  std::vector<nlohmann::json> per_seed;
  for (uint64_t seed : seeds) {
    const DatasetSplit split = Split(data, SplitAxis::kEpisode, test_fraction, seed);
    ProgressBar bar("flow physics seed " + std::to_string(seed), physics.training.iterations, !quiet);
    models::PhysicsFlowOptions run = physics;
    run.training.seed = seed;
    run.training.progress = [&bar](int it, int, double loss) { bar.Update(it, "loss " + std::to_string(loss)); };
    const models::FlowModel flow = models::FitPhysicsFlow(split.train.Flatten(), run);
    bar.Finish();
    const models::CfmShuffle shuffle = models::CfmShuffleRatio(flow, split.test.Flatten(), run.training.sigma, seed);
    nlohmann::json record = {{"seed", seed}, {"cfm_loss", {{"true", shuffle.loss_true}, {"shuffled", shuffle.loss_shuffled}}},
                             {"ratios", {{"cfm_shuffle", shuffle.ratio}}}};
    per_seed.push_back(record);
    if (!quiet) {
      std::fprintf(stderr, "seed %llu: CFM loss true %.5f, shuffled %.5f, ratio %.1fx\n",
                   static_cast<unsigned long long>(seed), shuffle.loss_true, shuffle.loss_shuffled, shuffle.ratio);
    }
  }
  nlohmann::json report = SeededReport(per_seed, seeds);
  physics.training.progress = nullptr;
  report["command"] = "flow physics";
  report["hpn_version"] = HPN_VERSION_STRING;
  report["config"] = physics.ToJson();
  report["config"]["training"].erase("seed");
  report["config"]["data"] = data_path;
  report["config"]["test_fraction"] = test_fraction;
  WriteJsonReport(report, out);
  if (!quiet) {
    std::printf("physics flow: CFM loss true %.5f vs shuffled actions %.5f: ratio %.1fx (std %.1f); wrote %s\n",
                report["cfm_loss"]["true"].get<double>(), report["cfm_loss"]["shuffled"].get<double>(),
                report["ratios"]["cfm_shuffle"].get<double>(), report["std"]["ratios"]["cfm_shuffle"].get<double>(),
                out.c_str());
  }
  return 0;
}

}  // namespace hpn::cli
