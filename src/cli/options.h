// Parsing helpers shared by the hpn tool's commands (Boost.Program_options).
#ifndef HPN_SRC_CLI_OPTIONS_H_
#define HPN_SRC_CLI_OPTIONS_H_

#include <iostream>
#include <string>

#include <boost/program_options.hpp>

#include "commands.h"

namespace hpn::cli {

namespace po = boost::program_options;

// Parses `args` into `values`. Returns false after printing help if --help was given;
// throws UsageError for anything the parser refuses.
inline bool ParseOptions(const std::string& command, const std::string& synopsis,
                         const Args& args, po::options_description& options,
                         po::variables_map& values,
                         const po::positional_options_description* positional = nullptr) {
  options.add_options()("help,h", "show this help");
  try {
    po::command_line_parser parser(args);
    parser.options(options);
    if (positional) parser.positional(*positional);
    po::store(parser.run(), values);
    if (values.count("help")) {
      std::cout << "usage: hpn " << command << " " << synopsis << "\n\n" << options << "\n";
      return false;
    }
    po::notify(values);
  } catch (const po::error& e) {
    throw UsageError{command, e.what()};
  }
  return true;
}

}  // namespace hpn::cli

#endif  // HPN_SRC_CLI_OPTIONS_H_
