// hpn: command-line tool for reverse scoring in habit / physics / nuisance world models.
#include <csignal>
#include <iostream>

#include "tool_main.h"

int main(int argc, char** argv) {
  // A file-size limit (ulimit -f) should fail the write, which removes its temporary
  // file, rather than kill the process and leave the temporary behind.
  std::signal(SIGXFSZ, SIG_IGN);
  return hpn::cli::ToolMain(argc, argv, {"hpn", "", [](const std::string& line) { std::cerr << line; }});
}
