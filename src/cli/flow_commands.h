// The subcommands of `hpn flow`, one file each.
#ifndef HPN_SRC_CLI_FLOW_COMMANDS_H_
#define HPN_SRC_CLI_FLOW_COMMANDS_H_

#include <string>

#include <Eigen/Core>

#include "commands.h"

namespace hpn::cli {

int RunFlowToyCommand(const Args& args);
int RunFlowTrain(const Args& args);
int RunFlowSample(const Args& args);
int RunFlowLogp(const Args& args);
int RunFlowPhysics(const Args& args);
int RunFlowAdapt(const Args& args);

// Writes columns of `points` (one point per column) as CSV rows under `header`, with an
// optional leading label column; atomically.
void WritePointsCsv(const std::string& path, const std::string& header,
                    const std::vector<std::pair<std::string, const Eigen::MatrixXd*>>& labelled_points);

}  // namespace hpn::cli

#endif  // HPN_SRC_CLI_FLOW_COMMANDS_H_
