// hpn adapt --data D --dynamics F --regime R --shots N --operator K ... --out report.json
// (AdaptOnce): the held-out operator's episodes are split in two (seeded); N shots are
// drawn from one half, the other half is the held-out evaluation set.
#include <cstdio>

#include "commands.h"
#include "flags.h"
#include "hpn/models/arm7/arm7_world.h"
#include "hpn/models/model_io.h"
#include "hpn/report.h"
#include "hpn/studies/adaptation_studies.h"
#include "model_flags.h"
#include "hpn/studies/progress_bars.h"
#include "training_flags.h"

namespace hpn::cli {

int RunAdapt(const Args& args) {
  std::string data_path, dynamics_path, regime, command, corrupt = "none", out, interface_hidden = "32", save_interface;
  int shots = 0, operator_id = 0;
  models::AdaptationOptions adaptation;
  Flags flags("adapt", "--data D --dynamics F --regime R --shots N --operator K --out R");
  flags.Required("data", &data_path, "dataset with the held-out operator")
      .Required("dynamics", &dynamics_path, "pretrained f* (hpn train dynamics)")
      .Required("regime", &regime, "freeze, finetune, scratch or clone (behaviour cloning: f is not read)")
      .Required("shots", &shots, "adaptation budget N (transitions)")
      .Required("operator", &operator_id, "the held-out operator K")
      .Optional("command", &command, "recompute u at oracle, mid or coarse (arm7 data)", "command level")
      .Add("corrupt", &corrupt, "corrupt the adaptation demos: ax2 records 2a for a (none: clean)")
      .Add("interface-hidden", &interface_hidden, "hidden widths of the interface g ('none' for linear)")
      .Add("action-weight", &adaptation.action_weight, "weight of the recorded-action term")
      .Required("out", &out, "report to write (JSON; - for standard output)")
      .Optional("save-interface", &save_interface,
                "also write the adapted g (JSON, with its dynamics file and world) for hpn rollout");
  AddTrainingFlags(flags, &adaptation.train);
  if (!flags.Parse(args)) return 0;
  const bool quiet = flags.Given("quiet");
  adaptation.interface_hidden = ParseWidths(flags, "interface-hidden", interface_hidden);
  flags.Check([&] {
    adaptation.regime = models::ParseAdaptationRegime(regime);
    adaptation.train.Validate();
    hpn::internal::CheckNonNegative("adapt", "action_weight", adaptation.action_weight);
  });
  if (shots < 1) flags.Fail("--shots is " + std::to_string(shots) + ", but must be at least 1");
  if (corrupt != "none" && corrupt != "ax2") flags.Fail("--corrupt is '" + corrupt + "', but must be none or ax2");
  flags.CheckOutput("out", out);
  if (flags.Given("save-interface")) flags.CheckOutput("save-interface", save_interface);

  Dataset data = ReadDatasetFlag(flags, "data", data_path);
  if (flags.Given("command")) {
    const models::CommandLevel level = flags.Check([&] { return models::ParseCommandLevel(command); });
    data = flags.Check([&] { return models::WithCommandLevel(data, level, adaptation.train.seed); });
  }
  if (operator_id < 0 || operator_id >= data.metadata.num_operators()) {
    flags.Fail("--operator " + std::to_string(operator_id) + " is not an operator of --data (it has " +
               std::to_string(data.metadata.num_operators()) + ")");
  }
  const models::DynamicsModel f_star = LoadDynamicsFlag(flags, "dynamics", dynamics_path);
  CheckFits(flags, f_star, "dynamics", data.metadata, "data");
  try {
    models::MakeAdaptationSets(data, operator_id, shots, adaptation.train.seed);  // a budget the data cannot meet
  } catch (const ArgumentError& e) {
    flags.Fail("--shots " + std::to_string(shots) + " with --operator " + std::to_string(operator_id) + ": " +
               e.message());
  }
  studies::ProgressBars bars(!quiet);
  studies::AdaptOnceResult adapted =
      studies::AdaptOnce(f_star, data, operator_id, shots, adaptation, corrupt == "ax2", bars.Context("adapt"));
  nlohmann::json& report = adapted.report;
  report["config"]["data"] = data_path;
  report["config"]["dynamics"] = dynamics_path;
  report["config"]["command_level"] = data.metadata.command_level;
  WriteJsonReport(report, out);
  if (flags.Given("save-interface")) {
    // The interface remembers what it was adapted through and on, for hpn rollout.
    nlohmann::json training = report["config"];
    training["world"] = data.metadata.world;
    training["world_config"] = nlohmann::json::parse(data.metadata.world_config_json, nullptr, false);
    training["heldout_mse"] = adapted.errors.heldout_mse;
    models::SaveInterfaceModel(adapted.interface, data.metadata.state.size(), data.metadata.command.size(), training,
                               save_interface);
  }
  if (!quiet) {
    std::fprintf(Flags::SummaryStream(out), "%s, N = %d, operator %d: held-out MSE %.4g, clean-physics MSE %.4g; wrote %s\n",
                 models::ToString(adaptation.regime), shots, operator_id, adapted.errors.heldout_mse,
                 adapted.errors.clean_physics_mse, out.c_str());
  }
  return 0;
}

}  // namespace hpn::cli
