// hpn adapt --data D --dynamics F --regime R --shots N --operator K ... --out report.json
//
// The held-out operator's episodes are split in two (seeded): N shots are drawn from
// one half, the other half is the held-out evaluation set.
#include <cstdio>
#include <iostream>

#include "commands.h"
#include "hpn/dataset_io.h"
#include "hpn/models/arm7_world.h"
#include "hpn/models/model_io.h"
#include "hpn/report.h"
#include "hpn/studies/adaptation_studies.h"
#include "options.h"
#include "progress_bars.h"

namespace hpn::cli {

int RunAdapt(const Args& args) {
  std::string data_path, dynamics_path, regime, command, corrupt, out, interface_hidden;
  int shots = 0, operator_id = 0;
  uint64_t seed = 0;
  models::AdaptationOptions adaptation;
  TrainingFlags flags;
  po::options_description options("options");
  options.add_options()
      ("data", po::value(&data_path)->required(), "dataset with the held-out operator")
      ("dynamics", po::value(&dynamics_path)->required(), "pretrained f* (hpn train dynamics)")
      ("regime", po::value(&regime)->required(), "freeze, finetune or scratch")
      ("shots", po::value(&shots)->required(), "adaptation budget N (transitions)")
      ("operator", po::value(&operator_id)->required(), "the held-out operator K")
      ("command", po::value(&command), "recompute u at oracle, mid or coarse (arm7 data)")
      ("corrupt", po::value(&corrupt), "corrupt the adaptation demos: ax2 records 2a for a")
      ("interface-hidden", po::value(&interface_hidden)->default_value("32"),
       "hidden widths of the interface g ('none' for linear)")
      ("action-weight", po::value(&adaptation.action_weight)->default_value(1.0),
       "weight of the recorded-action term")
      ("seed", po::value(&seed)->default_value(0), "seed of every random choice")
      ("out", po::value(&out)->required(), "report to write (JSON)")
      ("quiet,q", "no progress bar or summary");
  flags.Add(options, adaptation.train);
  po::variables_map values;
  if (!ParseOptions("adapt", "--data D --dynamics F --regime R --shots N --operator K --out R",
                    args, options, values)) {
    return 0;
  }
  const bool quiet = values.count("quiet") > 0;
  adaptation.regime = models::ParseAdaptationRegime(regime);
  adaptation.interface_hidden = ParseWidths("adapt", "interface-hidden", interface_hidden);
  adaptation.train = flags.Apply(adaptation.train);
  adaptation.train.seed = seed;
  if (shots < 1) throw UsageError{"adapt", "--shots must be at least 1"};
  if (values.count("corrupt") && corrupt != "ax2") {
    throw UsageError{"adapt", "--corrupt '" + corrupt + "' is unknown (ax2)"};
  }

  Dataset data = ReadDataset(data_path);
  if (values.count("command")) {
    data = models::WithCommandLevel(data, models::ParseCommandLevel(command), seed);
  }
  if (operator_id < 0 || operator_id >= data.metadata.num_operators()) {
    throw UsageError{"adapt", "--operator " + std::to_string(operator_id) +
                                  " is not an operator of " + data_path};
  }
  const models::DynamicsModel f_star = models::LoadDynamicsModel(dynamics_path);
  if (f_star.state_dim() != data.metadata.state.size() ||
      f_star.action_dim() != data.metadata.action.size()) {
    throw UsageError{"adapt", dynamics_path + " maps (" + std::to_string(f_star.state_dim()) +
                                  ", " + std::to_string(f_star.action_dim()) + ") but " +
                                  data_path + " has state " +
                                  std::to_string(data.metadata.state.size()) + ", action " +
                                  std::to_string(data.metadata.action.size())};
  }
  try {
    models::MakeAdaptationSets(data, operator_id, shots, seed);  // refuses a budget the data cannot meet
  } catch (const std::invalid_argument& e) {
    throw UsageError{"adapt", e.what()};
  }
  ProgressBars bars(!quiet);
  nlohmann::json report =
      studies::AdaptOnce(f_star, data, operator_id, shots, adaptation, corrupt == "ax2", bars.Context("adapt"));
  report["config"]["data"] = data_path;
  report["config"]["dynamics"] = dynamics_path;
  report["config"]["command"] = data.metadata.command_level;
  WriteJsonReport(report, out);
  if (!quiet) {
    std::printf("%s, N = %d, operator %d: held-out MSE %.4g, clean-physics MSE %.4g; wrote %s\n",
                models::ToString(adaptation.regime), shots, operator_id, report["heldout_mse"].get<double>(),
                report["clean_physics_mse"].get<double>(), out.c_str());
  }
  return 0;
}

}  // namespace hpn::cli
