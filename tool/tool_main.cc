#include "tool_main.h"

#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "hpn/argument_error.h"
#include "hpn/error.h"
#include "hpn/internal/strict_json.h"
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

// For a program that runs the tool (Python's hpn.run): with HPN_ERROR_FILE set, the
// failure's kind (usage, data, argument or error) and message as JSON there, so it can
// raise the exception the library would have. Bytes that are not UTF-8 (a path's) are
// replaced, not thrown over.
void RecordError(const char* kind, const std::string& message) {
  const char* path = std::getenv("HPN_ERROR_FILE");
  if (path == nullptr || *path == '\0') return;
  std::ofstream(path) << nlohmann::json{{"kind", kind}, {"message", message}}.dump(
                             -1, ' ', false, nlohmann::json::error_handler_t::replace)
                      << "\n";
}

// Reports "<prefix>: error: <message>" and records it; returns the exit code.
int Fail(const ToolIdentity& id, const std::string& prefix, const char* kind, const std::string& message, int code) {
  id.report_error(prefix + id.where + ": error: " + message + "\n");
  RecordError(kind, message);
  return code;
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
    return Fail(id, id.name, "usage", "unknown command '" + std::string(argv[1]) + "' (see '" + id.name + " --help')", 2);
  }
  try {
    return RunCommand(argv[1], Args(argv + 2, argv + argc));
  } catch (const UsageError& e) {
    return Fail(id, id.name + " " + e.command, "usage",
                OneLine(e.message) + " (see '" + id.name + " " + e.command + " --help')", 2);
  } catch (const DatasetError& e) {
    return Fail(id, id.name + " " + CurrentCommand(), "data", OneLine(e.what()), 1);
  } catch (const std::exception& e) {
    // A library's argument check speaks of its own function; a user reads the message.
    const auto* argument = dynamic_cast<const ArgumentError*>(&e);
    const bool bad_argument = argument != nullptr || dynamic_cast<const std::invalid_argument*>(&e) != nullptr ||
                              dynamic_cast<const std::domain_error*>(&e) != nullptr;
    // The JSON library's own tag ("[json.exception.type_error.302] ") says nothing to a user.
    const auto* json = dynamic_cast<const nlohmann::json::exception*>(&e);
    const std::string message = argument ? argument->message()
                                : json   ? internal::JsonLibraryMessage(*json)
                                         : std::string(e.what());
    return Fail(id, id.name + " " + CurrentCommand(), bad_argument ? "argument" : "error", OneLine(message), 1);
  }
}

}  // namespace hpn::cli
