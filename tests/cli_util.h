// Runs the hpn tool from a test as a user would, capturing its exit code and output.
#ifndef HPN_TESTS_CLI_UTIL_H_
#define HPN_TESTS_CLI_UTIL_H_

#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

namespace hpn::testing {

struct Result {
  int exit_code;
  std::string out;  // stdout and stderr together
};

// Runs a shell command line with stderr joined to stdout.
inline Result RunCommand(const std::string& command_line) {
  const std::string command = command_line + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  Result result{-1, ""};
  char buffer[4096];
  while (size_t n = fread(buffer, 1, sizeof buffer, pipe)) result.out.append(buffer, n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

// The tool's path, and a small arm7 world's generate flags (3 operators, 2 tasks, 2
// episodes of 30 steps) for tests of what the tool writes, not of what it finds.
inline const std::string kToolPath = HPN_TOOL_PATH;
inline const std::string kSmallWorld = "--seed 1 --operators 3 --tasks 2 --episodes 2 --steps 30";

inline Result RunHpn(const std::string& arguments) {
  return RunCommand(std::string(HPN_TOOL_PATH) + " " + arguments);
}

// A JSON file the tool or a notebook wrote.
inline nlohmann::json ReadJsonFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

inline size_t CountLines(const std::string& text) {
  return std::count(text.begin(), text.end(), '\n');
}

}  // namespace hpn::testing

#endif  // HPN_TESTS_CLI_UTIL_H_
