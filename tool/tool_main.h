// The body of the tools' main(): hpn's, and hpn-mpi's on every rank.
#ifndef HPN_TOOL_TOOL_MAIN_H_
#define HPN_TOOL_TOOL_MAIN_H_

#include <functional>
#include <string>

namespace hpn::cli {

struct ToolIdentity {
  std::string name = "hpn";  // in messages: "hpn score: error: ..."
  std::string where;         // after the command, e.g. " (rank 1 of 3)"; empty for hpn
  // Receives each error line (newline included); hpn writes it to stderr.
  std::function<void(const std::string&)> report_error;
};

// Usage, --version, or one command: its exit code. A failure becomes one line,
// "<name> <command><where>: error: <what>", exit 1 (2 for a bad command line).
int ToolMain(int argc, char** argv, const ToolIdentity& identity);

}  // namespace hpn::cli

#endif  // HPN_TOOL_TOOL_MAIN_H_
