// The hpn tool's commands. Each takes the arguments after its name and returns the
// process exit code; errors propagate as exceptions, which main() prints as one line.
#ifndef HPN_TOOL_COMMANDS_H_
#define HPN_TOOL_COMMANDS_H_

#include <map>
#include <string>
#include <vector>

namespace hpn::cli {

using Args = std::vector<std::string>;

int RunGenerate(const Args& args);
int RunImport(const Args& args);
int RunInfo(const Args& args);
int RunDemo(const Args& args);
int RunTrain(const Args& args);
int RunAdapt(const Args& args);
int RunRollout(const Args& args);
int RunScore(const Args& args);
int RunAssign(const Args& args);
int RunPast(const Args& args);
int RunFlow(const Args& args);
int RunIntervene(const Args& args);
int RunMultistep(const Args& args);
int RunLouo(const Args& args);
int RunCrossTask(const Args& args);
int RunFingerprint(const Args& args);
int RunPixel(const Args& args);

// Thrown for a bad command line; main() prints it with a pointer to --help, exit 2.
struct UsageError {
  std::string command;
  std::string message;
};

// The (sub)command that is running ("flow sample"), for main()'s error prefix.
void SetCurrentCommand(const std::string& command);
const std::string& CurrentCommand();

// The table of commands: name -> what runs it and its line in `hpn --help`.
struct Command {
  int (*run)(const Args&);
  const char* summary;
};
const std::map<std::string, Command>& Commands();

// One subcommand of a command that has several (hpn flow train, hpn train habit).
struct Subcommand {
  const char* name;
  int (*run)(const Args&);
  const char* summary;
};
// Runs the subcommand args[0] names on the rest of args; --help lists them. None, or an
// unknown name, is a UsageError saying `what` it is ("subcommand", "model") and the names
// there are.
int RunSubcommand(const std::string& command, const std::vector<Subcommand>& subcommands, const Args& args,
                  const char* what = "subcommand");

// Runs `hpn NAME ARGS...` in this process (the tools' main(), tests/plugin_world_test.cc): the command's
// exit code; a bad command line throws UsageError, a library failure its exception.
int RunCommand(const std::string& name, const Args& args);

}  // namespace hpn::cli

#endif  // HPN_TOOL_COMMANDS_H_
