// hpn info FILE [--json]
#include <iostream>

#include "commands.h"
#include "hpn/dataset_io.h"
#include "hpn/report.h"
#include "options.h"

namespace hpn::cli {

int RunInfo(const Args& args) {
  std::string file;
  po::options_description options("options");
  options.add_options()
      ("file", po::value(&file)->required(), "dataset file (.h5, .hdf5 or .csv)")
      ("json", "print the summary as JSON (keys num_operators, num_tasks, num_episodes, "
               "num_transitions, operators, tasks, ...)");
  po::positional_options_description positional;
  positional.add("file", 1);
  po::variables_map values;
  if (!ParseOptions("info", "FILE [--json]", args, options, values, &positional)) return 0;

  const nlohmann::json summary = SummarizeDataset(ReadDataset(file));
  if (values.count("json")) {
    std::cout << summary.dump(2) << "\n";
  } else {
    std::cout << file << "\n" << FormatDatasetSummary(summary);
  }
  return 0;
}

}  // namespace hpn::cli
