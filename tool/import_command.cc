// hpn import robomimic IN.hdf5 --state KEYS [--command KEYS] [--operator-from WHERE]
//     [--dt S] --out OUT.h5   (hpn/robomimic_import.h)
#include <fstream>
#include <iostream>
#include <vector>

#include "commands.h"
#include "flags.h"
#include "hpn/dataset_io.h"
#include "hpn/internal/comma_list.h"
#include "hpn/report.h"
#include "hpn/robomimic_import.h"

namespace hpn::cli {

namespace {

std::vector<std::string> Keys(const std::string& text) {
  std::vector<std::string> keys;
  for (const std::string_view key : hpn::internal::SplitCommaList(text)) {
    if (!key.empty()) keys.emplace_back(key);
  }
  return keys;
}

// {"demo_0": "alice", "demo_1": 3, ...}: names or numbers.
std::map<std::string, std::string> ReadOperatorMap(const Flags& flags, const std::string& path) {
  std::ifstream in(path);
  if (!in) flags.Fail("--operator-from " + path + ": cannot open the file");
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (!j.is_object()) flags.Fail("--operator-from " + path + ": expected a JSON object {\"demo_0\": operator, ...}");
  std::map<std::string, std::string> map;
  for (const auto& [demo, op] : j.items()) {
    if (op.is_string()) {
      map[demo] = op.get<std::string>();
    } else if (op.is_number_integer()) {
      map[demo] = std::to_string(op.get<int64_t>());
    } else {
      flags.Fail("--operator-from " + path + ": the operator of " + demo + " must be a name or an integer");
    }
  }
  return map;
}

int ImportRobomimicFile(const Args& args) {
  std::string in, out, state, command, operator_from;
  double dt = 0.0;
  Flags flags("import robomimic", "IN.hdf5 --state obs/KEY[,...] [--command KEY,...] [--operator-from WHERE] --out OUT.h5");
  flags.Required("in", &in, "robomimic dataset (HDF5: data/demo_<N>/{actions, obs/*, next_obs/*}, mask/*)")
      .Required("state", &state, "comma list of demo keys whose values, concatenated, are z (e.g. obs/robot0_joint_pos)")
      .Optional("command", &command,
                "comma list of demo keys that are the command u (default: a constant u = [1], a habit of z alone)")
      .Optional("operator-from", &operator_from,
                "a demo attribute, a JSON file {demo: operator}, or mask:TEXT (the filter keys containing TEXT, "
                "e.g. mask:operator); default: one operator")
      .Optional("dt", &dt, "seconds per step (default: 1 / env_args' control_freq)")
      .Required("out", &out, "hpn dataset to write (.h5 or .csv)")
      .Switch("quiet,q", "no summary")
      .Positional("in");
  if (!flags.Parse(args)) return 0;
  RobomimicImport options;
  options.state_keys = Keys(state);
  if (options.state_keys.empty()) flags.Fail("--state names no key");
  if (flags.Given("command")) {
    options.command_keys = Keys(command);
    if (options.command_keys.empty()) flags.Fail("--command names no key (leave it out for a constant command)");
  }
  if (flags.Given("operator-from")) {
    if (operator_from.size() > 5 && operator_from.substr(operator_from.size() - 5) == ".json") {
      options.operator_map = ReadOperatorMap(flags, operator_from);
    } else {
      flags.CheckFlag("operator-from", [&] { SetOperatorSource(&options, operator_from); });
    }
  }
  if (flags.Given("dt")) {
    if (!(dt > 0.0)) flags.Fail("--dt is " + std::to_string(dt) + ", but must be positive");
    options.dt = dt;
  }
  flags.CheckOutput("out", out);
  const Dataset data = [&] {
    try {
      return ImportRobomimic(in, options);
    } catch (const DatasetError& e) {
      // The library says what is missing; the flag that gives it is the front end's to name.
      if (e.kind() == DatasetErrorKind::kMissingField && e.where().field.ends_with("control_freq")) {
        flags.Fail(std::string(e.what()) + " (give it with --dt SECONDS)");
      }
      throw;
    }
  }();
  WriteDataset(data, out);
  if (!flags.Given("quiet")) {
    std::cout << "imported " << in << " -> " << out << "\n" << FormatDatasetSummary(SummarizeDataset(data));
  }
  return 0;
}

}  // namespace

int RunImport(const Args& args) {
  static const std::vector<Subcommand> formats = {
      {"robomimic", ImportRobomimicFile, "a robomimic HDF5 file: IN.hdf5 --state KEYS [options] --out OUT.h5"},
  };
  return RunSubcommand("import", formats, args, "format");
}

}  // namespace hpn::cli
