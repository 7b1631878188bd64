// hpn: command-line tool for reverse scoring in habit / physics / nuisance world models.
#include <csignal>
#include <cstring>
#include <exception>
#include <iostream>
#include <string>

#include "commands.h"
#include "hpn/argument_error.h"
#include "hpn/version.h"

namespace {

void PrintUsage(std::ostream& out) {
  out << "usage: hpn <command> [options]   (hpn <command> --help for its options)\n\n"
         "commands:\n";
  for (const auto& [name, command] : hpn::cli::Commands()) {
    out << "  " << name << std::string(12 - name.size(), ' ') << command.summary << "\n";
  }
}

// One line, no newlines inside: messages may come from libraries.
std::string OneLine(std::string text) {
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  // A file-size limit (ulimit -f) should fail the write, which removes its temporary
  // file, rather than kill the process and leave the temporary behind.
  std::signal(SIGXFSZ, SIG_IGN);
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    PrintUsage(argc < 2 ? std::cerr : std::cout);
    return argc < 2 ? 2 : 0;
  }
  if (!std::strcmp(argv[1], "--version")) {
    std::cout << "hpn " << HPN_VERSION_STRING << "\n";
    return 0;
  }
  if (!hpn::cli::Commands().count(argv[1])) {
    std::cerr << "hpn: error: unknown command '" << argv[1] << "' (see 'hpn --help')\n";
    return 2;
  }
  try {
    return hpn::cli::RunCommand(argv[1], hpn::cli::Args(argv + 2, argv + argc));
  } catch (const hpn::cli::UsageError& e) {
    std::cerr << "hpn " << e.command << ": error: " << OneLine(e.message) << " (see 'hpn "
              << e.command << " --help')\n";
    return 2;
  } catch (const std::exception& e) {
    // A library's argument check speaks of its own function; a user reads the message.
    const auto* argument = dynamic_cast<const hpn::ArgumentError*>(&e);
    std::cerr << "hpn " << hpn::cli::CurrentCommand() << ": error: "
              << OneLine(argument ? argument->message() : e.what()) << "\n";
    return 1;
  }
}
