// Parsing helpers shared by the hpn tool's commands (Boost.Program_options).
#ifndef HPN_SRC_CLI_OPTIONS_H_
#define HPN_SRC_CLI_OPTIONS_H_

#include <iostream>
#include <algorithm>
#include <string>
#include <vector>

#include <boost/program_options.hpp>

#include "commands.h"
#include "hpn/internal/comma_list.h"
#include "hpn/models/trainer.h"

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

// "3,0,5" -> {3, 0, 5}; "" or "none" -> {}. Throws UsageError naming --option for a
// value that is not an integer or is below min_value.
inline std::vector<int> ParseIntList(const std::string& command, const std::string& option,
                                     const std::string& text, int min_value) {
  std::vector<int> values;
  if (text.empty() || text == "none") return values;
  for (std::string_view view : hpn::internal::SplitCommaList(text)) {
    const std::string part(view);
    int value = 0;
    try {
      size_t used = 0;
      value = std::stoi(part, &used);
      if (used != part.size()) throw std::invalid_argument(part);
    } catch (const std::exception&) {
      throw UsageError{command, "--" + option + " must be a comma-separated list of integers, not '" + text + "'"};
    }
    if (value < min_value) {
      throw UsageError{command, "--" + option + " values must be at least " + std::to_string(min_value)};
    }
    values.push_back(value);
  }
  return values;
}

// "0,1,2" -> {0, 1, 2}. Throws UsageError naming --option for a value that is not a
// non-negative integer.
inline std::vector<uint64_t> ParseSeeds(const std::string& command, const std::string& text,
                                        const std::string& option = "seeds") {
  std::vector<uint64_t> seeds;
  for (std::string_view view : hpn::internal::SplitCommaList(text)) {
    const std::string part(view);
    try {
      size_t used = 0;
      if (part.empty() || part[0] == '-') throw std::invalid_argument(part);
      seeds.push_back(std::stoull(part, &used));
      if (used != part.size()) throw std::invalid_argument(part);
    } catch (const std::exception&) {
      throw UsageError{command, "--" + option + " must be a comma-separated list of non-negative integers, not '" +
                                    text + "'"};
    }
  }
  return seeds;
}

// "256,256" -> {256, 256}; "" or "none" -> {} (no hidden layer).
inline std::vector<int> ParseWidths(const std::string& command, const std::string& option,
                                    const std::string& text) {
  return ParseIntList(command, option, text, 1);
}

// Training options shared by every command that trains, with a progress bar on stderr.
struct TrainingFlags {
  int epochs = 0;
  int batch_size = 0;
  double learning_rate = 0.0;
  double validation_fraction = 0.0;
  int patience = 0;

  void Add(po::options_description& options, const models::TrainOptions& defaults) {
    options.add_options()
        ("epochs", po::value(&epochs)->default_value(defaults.epochs), "training epochs")
        ("batch-size", po::value(&batch_size)->default_value(defaults.batch_size), "minibatch size")
        ("lr", po::value(&learning_rate)->default_value(defaults.learning_rate),
         "Adam learning rate (cosine decay)")
        ("validation", po::value(&validation_fraction)->default_value(defaults.validation_fraction),
         "fraction of episodes held out for early stopping and the noise fit")
        ("patience", po::value(&patience)->default_value(defaults.patience),
         "epochs without validation improvement before stopping");
  }
  models::TrainOptions Apply(models::TrainOptions t) const {
    t.epochs = epochs;
    t.batch_size = batch_size;
    t.learning_rate = learning_rate;
    t.validation_fraction = validation_fraction;
    t.patience = patience;
    return t;
  }
};

}  // namespace hpn::cli

#endif  // HPN_SRC_CLI_OPTIONS_H_
