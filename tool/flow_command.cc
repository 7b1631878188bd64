// hpn flow toy|train|sample|logp|physics|adapt: flows (docs/method.md §5).
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>

#include "commands.h"
#include "flow_commands.h"

namespace hpn::cli {

int RunFlow(const Args& args) {
  static const std::map<std::string, std::pair<int (*)(const Args&), const char*>> subcommands = {
      {"toy", {RunFlowToyCommand, "experiment (a): a 2-D toy flow, W2 and NFE"}},
      {"train", {RunFlowTrain, "train a flow (a toy target, or a physics flow p(z' | z, a) on a dataset)"}},
      {"sample", {RunFlowSample, "sample a trained flow with CVODE"}},
      {"logp", {RunFlowLogp, "exact log-densities of points under a trained flow"}},
      {"physics", {RunFlowPhysics, "experiment (b): CFM loss with true vs shuffled actions"}},
      {"adapt", {RunFlowAdapt, "experiment (c): frozen physics flow + thin g vs a scratch flow"}},
  };
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    std::ostream& out = args.empty() ? std::cerr : std::cout;
    out << "usage: hpn flow <subcommand> [options]   (hpn flow <subcommand> --help)\n\nsubcommands:\n";
    for (const auto& [name, entry] : subcommands) {
      out << "  " << name << std::string(10 - name.size(), ' ') << entry.second << "\n";
    }
    return args.empty() ? 2 : 0;
  }
  const auto it = subcommands.find(args[0]);
  if (it == subcommands.end()) throw UsageError{"flow", "unknown subcommand '" + args[0] + "'"};
  return it->second.first(Args(args.begin() + 1, args.end()));
}

}  // namespace hpn::cli
