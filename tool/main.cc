// hpn: command-line tool for reverse scoring in habit / physics / nuisance world models.
#include <csignal>
#include <iostream>

#include "hpn/temporary_files.h"
#include "tool_main.h"

int main(int argc, char** argv) {
  // A file-size limit (ulimit -f) fails the write with EFBIG, which removes its temporary
  // file and leaves the old target, rather than kill the process with SIGXFSZ.
  std::signal(SIGXFSZ, SIG_IGN);
  // SIGINT and SIGTERM remove the temporary files in flight, then end the process as
  // the signal would have.
  hpn::RemoveTemporaryFilesOnSignals();
  return hpn::cli::ToolMain(argc, argv, {"hpn", "", [](const std::string& line) { std::cerr << line; }});
}
