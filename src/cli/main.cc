// hpn: command-line tool for reverse scoring in habit / physics / nuisance world models.
#include <csignal>
#include <cstring>
#include <exception>
#include <iostream>
#include <map>
#include <string>

#include "commands.h"
#include "hpn/argument_error.h"
#include "hpn/version.h"

namespace {

struct Command {
  int (*run)(const hpn::cli::Args&);
  const char* summary;
};

const std::map<std::string, Command>& Commands() {
  static const std::map<std::string, Command> commands = {
      {"adapt", {hpn::cli::RunAdapt, "adapt to a held-out operator: freeze, finetune, scratch or clone"}},
      {"rollout", {hpn::cli::RunRollout, "closed-loop episodes of the stack world: success of an adapted g"}},
      {"assign", {hpn::cli::RunAssign, "assign episodes to operators (Ipopt, soft weights)"}},
      {"demo", {hpn::cli::RunDemo, "run the main job on the embedded arm7 world"}},
      {"flow", {hpn::cli::RunFlow, "flows: toy, train, sample, logp, physics, adapt (OT-CFM, CVODE)"}},
      {"fingerprint", {hpn::cli::RunFingerprint, "classify operators from habit residuals per phase (+ scramble)"}},
      {"generate", {hpn::cli::RunGenerate, "generate a dataset from a world (arm7)"}},
      {"import", {hpn::cli::RunImport, "import a robomimic dataset (HDF5) as an hpn dataset"}},
      {"info", {hpn::cli::RunInfo, "summarise a dataset file (.h5 or .csv)"}},
      {"intervene", {hpn::cli::RunIntervene, "f's error ratios: shuffle, mix, swap_user, zero actions"}},
      {"louo", {hpn::cli::RunLouo, "leave one operator out: f from others vs self vs a single other"}},
      {"multistep", {hpn::cli::RunMultistep, "unrolled f: true vs shuffled action sequences at H steps"}},
      {"pixel", {hpn::cli::RunPixel, "pixels: train, eval, intervene, multistep, adapt, score (rendered frames, do(c))"}},
      {"past", {hpn::cli::RunPast, "MAP past (Ceres) or habit-likely feasible past (Ipopt)"}},
      {"score", {hpn::cli::RunScore, "posterior mass over candidate pasts under operator priors"}},
      {"train", {hpn::cli::RunTrain, "train dynamics f or habit models g on a dataset"}},
  };
  return commands;
}

void PrintUsage(std::ostream& out) {
  out << "usage: hpn <command> [options]   (hpn <command> --help for its options)\n\n"
         "commands:\n";
  for (const auto& [name, command] : Commands()) {
    out << "  " << name << std::string(12 - name.size(), ' ') << command.summary << "\n";
  }
}

// One line, no newlines inside: messages may come from libraries.
std::string OneLine(std::string text) {
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return text;
}

std::string& Current() {
  static std::string command;
  return command;
}

}  // namespace

namespace hpn::cli {
void SetCurrentCommand(const std::string& command) { Current() = command; }
const std::string& CurrentCommand() { return Current(); }
}  // namespace hpn::cli

int main(int argc, char** argv) {
  // A file-size limit (ulimit -f) should fail the write, which removes its temporary
  // file, rather than kill the process and leave the temporary behind.
  std::signal(SIGXFSZ, SIG_IGN);
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    PrintUsage(argc < 2 ? std::cerr : std::cout);
    return argc < 2 ? 2 : 0;
  }
  if (!std::strcmp(argv[1], "--version")) {
    std::cout << "hpn " << HPN_VERSION_STRING << "\n";
    return 0;
  }
  const auto it = Commands().find(argv[1]);
  if (it == Commands().end()) {
    std::cerr << "hpn: error: unknown command '" << argv[1] << "' (see 'hpn --help')\n";
    return 2;
  }
  const hpn::cli::Args args(argv + 2, argv + argc);
  hpn::cli::SetCurrentCommand(it->first);
  try {
    return it->second.run(args);
  } catch (const hpn::cli::UsageError& e) {
    std::cerr << "hpn " << e.command << ": error: " << OneLine(e.message) << " (see 'hpn "
              << e.command << " --help')\n";
    return 2;
  } catch (const std::exception& e) {
    // A library's argument check speaks of its own function; a user reads the message.
    const auto* argument = dynamic_cast<const hpn::ArgumentError*>(&e);
    std::cerr << "hpn " << hpn::cli::CurrentCommand() << ": error: "
              << OneLine(argument ? argument->message() : e.what()) << "\n";
    return 1;
  }
}
