// Runs the hpn tool from a test as a user would, capturing its exit code and output.
#ifndef HPN_TESTS_CLI_UTIL_H_
#define HPN_TESTS_CLI_UTIL_H_

#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <string>

namespace hpn::testing {

struct Result {
  int exit_code;
  std::string out;  // stdout and stderr together
};

inline Result RunHpn(const std::string& arguments) {
  const std::string command = std::string(HPN_TOOL_PATH) + " " + arguments + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  Result result{-1, ""};
  char buffer[4096];
  while (size_t n = fread(buffer, 1, sizeof buffer, pipe)) result.out.append(buffer, n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

inline size_t CountLines(const std::string& text) {
  return std::count(text.begin(), text.end(), '\n');
}

}  // namespace hpn::testing

#endif  // HPN_TESTS_CLI_UTIL_H_
