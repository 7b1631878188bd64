// The hpn tool's table of commands, and the dispatch of a command's subcommands.
#include "commands.h"

#include <algorithm>
#include <iostream>
#include <stdexcept>

namespace hpn::cli {

namespace {

std::string& Current() {
  static std::string command;
  return command;
}

}  // namespace

const std::map<std::string, Command>& Commands() {
  static const std::map<std::string, Command> commands = {
      {"adapt", {RunAdapt, "adapt to a held-out operator: freeze, finetune, scratch or clone"}},
      {"rollout", {RunRollout, "closed-loop episodes of the stack world: success of an adapted g"}},
      {"assign", {RunAssign, "assign episodes to operators (Ipopt, soft weights)"}},
      {"cross-task", {RunCrossTask, "leave one task out: habits and f trained without a task, read on it"}},
      {"demo", {RunDemo, "run the main job on a registered world (arm7 by default)"}},
      {"flow", {RunFlow, "flows: toy, train, sample, logp, physics, adapt (OT-CFM, CVODE)"}},
      {"fingerprint", {RunFingerprint, "classify operators from habit residuals per phase (+ scramble)"}},
      {"generate", {RunGenerate, "generate a dataset from a registered world (arm7, stack)"}},
      {"import", {RunImport, "import a robomimic dataset (HDF5) as an hpn dataset"}},
      {"info", {RunInfo, "summarise a dataset file (.h5 or .csv)"}},
      {"intervene", {RunIntervene, "f's error ratios: shuffle, mix, swap_user, zero actions"}},
      {"louo", {RunLouo, "leave one operator out: f from others vs self vs a single other"}},
      {"multistep", {RunMultistep, "unrolled f: true vs shuffled action sequences at H steps"}},
      {"pixel", {RunPixel, "pixels: train, eval, intervene, multistep, adapt, score (rendered frames, do(c))"}},
      {"past", {RunPast, "MAP past (Ceres) or habit-likely feasible past (Ipopt)"}},
      {"score", {RunScore, "posterior mass over candidate pasts under operator priors"}},
      {"train", {RunTrain, "train dynamics f or habit models g on a dataset"}},
  };
  return commands;
}

int RunCommand(const std::string& name, const Args& args) {
  const auto it = Commands().find(name);
  if (it == Commands().end()) throw std::invalid_argument("unknown command '" + name + "' (see 'hpn --help')");
  SetCurrentCommand(it->first);
  return it->second.run(args);
}

int RunSubcommand(const std::string& command, const std::vector<Subcommand>& subcommands, const Args& args,
                  const char* what) {
  std::string names;
  for (const Subcommand& s : subcommands) names += (names.empty() ? "" : ", ") + std::string(s.name);
  if (args.empty()) throw UsageError{command, "say which " + std::string(what) + ": " + names};
  if (args[0] == "--help" || args[0] == "-h") {
    std::cout << "usage: hpn " << command << " <" << what << "> [options]   (hpn " << command << " <" << what
              << "> --help)\n\n" << what << "s:\n";
    size_t width = 0;
    for (const Subcommand& s : subcommands) width = std::max(width, std::string(s.name).size());
    for (const Subcommand& s : subcommands) {
      std::cout << "  " << s.name << std::string(width + 2 - std::string(s.name).size(), ' ') << s.summary << "\n";
    }
    return 0;
  }
  const auto it = std::find_if(subcommands.begin(), subcommands.end(),
                               [&](const Subcommand& s) { return args[0] == s.name; });
  if (it == subcommands.end()) {
    throw UsageError{command, "unknown " + std::string(what) + " '" + args[0] + "' (" + names + ")"};
  }
  return it->run(Args(args.begin() + 1, args.end()));
}

void SetCurrentCommand(const std::string& command) { Current() = command; }
const std::string& CurrentCommand() { return Current(); }

}  // namespace hpn::cli
