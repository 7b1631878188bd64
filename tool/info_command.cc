// hpn info FILE [--json]
#include <iostream>

#include "commands.h"
#include "flags.h"
#include "hpn/report.h"
#include "hpn/studies/seeded_runs.h"
#include "model_flags.h"

namespace hpn::cli {

int RunInfo(const Args& args) {
  std::string file;
  Flags flags("info", "FILE [--json]");
  flags.Required("file", &file, "dataset file (.h5, .hdf5 or .csv)")
      .Switch("json",
              "print the summary as JSON (keys num_operators, num_tasks, num_episodes, num_transitions, operators, "
              "tasks, ...)")
      .Positional("file");
  if (!flags.Parse(args)) return 0;
  nlohmann::json summary = SummarizeDataset(ReadDatasetFlag(flags, "file", file));
  if (flags.Given("json")) {
    studies::StampReport(summary, "info", "info", {{"file", file}});
    std::cout << summary.dump(2) << "\n";
  } else {
    std::cout << file << "\n" << FormatDatasetSummary(summary);
  }
  return 0;
}

}  // namespace hpn::cli
