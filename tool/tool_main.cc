#include "tool_main.h"

#include <cstring>
#include <exception>
#include <iostream>

#include "commands.h"
#include "hpn/argument_error.h"
#include "hpn/version.h"

namespace hpn::cli {
namespace {

void PrintUsage(std::ostream& out, const std::string& name) {
  out << "usage: " << name << " <command> [options]   (" << name << " <command> --help for its options)\n\n"
      << "commands:\n";
  for (const auto& [command_name, command] : Commands()) {
    out << "  " << command_name << std::string(12 - command_name.size(), ' ') << command.summary << "\n";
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

int ToolMain(int argc, char** argv, const ToolIdentity& id) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    PrintUsage(argc < 2 ? std::cerr : std::cout, id.name);
    return argc < 2 ? 2 : 0;
  }
  if (!std::strcmp(argv[1], "--version")) {
    std::cout << id.name << " " << HPN_VERSION_STRING << "\n";
    return 0;
  }
  if (!Commands().count(argv[1])) {
    id.report_error(id.name + id.where + ": error: unknown command '" + argv[1] + "' (see '" + id.name +
                    " --help')\n");
    return 2;
  }
  try {
    return RunCommand(argv[1], Args(argv + 2, argv + argc));
  } catch (const UsageError& e) {
    id.report_error(id.name + " " + e.command + id.where + ": error: " + OneLine(e.message) + " (see '" + id.name +
                    " " + e.command + " --help')\n");
    return 2;
  } catch (const std::exception& e) {
    // A library's argument check speaks of its own function; a user reads the message.
    const auto* argument = dynamic_cast<const ArgumentError*>(&e);
    id.report_error(id.name + " " + CurrentCommand() + id.where + ": error: " +
                    OneLine(argument ? argument->message() : e.what()) + "\n");
    return 1;
  }
}

}  // namespace hpn::cli
