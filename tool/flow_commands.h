// The subcommands of `hpn flow` (flow_toy_command.cc, flow_model_commands.cc,
// flow_experiment_commands.cc).
#ifndef HPN_TOOL_FLOW_COMMANDS_H_
#define HPN_TOOL_FLOW_COMMANDS_H_

#include "commands.h"

namespace hpn::cli {

int RunFlowToyCommand(const Args& args);
int RunFlowTrain(const Args& args);
int RunFlowSample(const Args& args);
int RunFlowLogp(const Args& args);
int RunFlowPhysics(const Args& args);
int RunFlowAdapt(const Args& args);

}  // namespace hpn::cli

#endif  // HPN_TOOL_FLOW_COMMANDS_H_
