// hpn flow toy|train|sample|logp|physics|adapt: flows (docs/method.md §5).
#include <vector>

#include "commands.h"
#include "flow_commands.h"

namespace hpn::cli {

int RunFlow(const Args& args) {
  static const std::vector<Subcommand> subcommands = {
      {"adapt", RunFlowAdapt, "experiment (c): frozen physics flow + thin g vs a scratch flow"},
      {"logp", RunFlowLogp, "exact log-densities of points under a trained flow"},
      {"physics", RunFlowPhysics, "experiment (b): CFM loss with true vs shuffled actions"},
      {"sample", RunFlowSample, "sample a trained flow with CVODE"},
      {"toy", RunFlowToyCommand, "experiment (a): a 2-D toy flow, W2 and NFE"},
      {"train", RunFlowTrain, "train a flow (a toy target, or a physics flow p(z' | z, a) on a dataset)"},
  };
  return RunSubcommand("flow", subcommands, args);
}

}  // namespace hpn::cli
