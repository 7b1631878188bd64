// The subcommands of `hpn pixel` that train and read a pixel model file
// (pixel_model_commands.cc); the studies are in pixel_command.cc.
#ifndef HPN_TOOL_PIXEL_COMMANDS_H_
#define HPN_TOOL_PIXEL_COMMANDS_H_

#include "commands.h"

namespace hpn::cli {

int RunPixelTrain(const Args& args);
int RunPixelEval(const Args& args);

}  // namespace hpn::cli

#endif  // HPN_TOOL_PIXEL_COMMANDS_H_
