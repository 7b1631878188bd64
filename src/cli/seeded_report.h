// The report of a study repeated over seeds: the mean of every figure at the top level,
// "std" beside it, "per_seed" and "seeds" (PROTOCOL §7); with a command, also "command"
// and "hpn_version".
#ifndef HPN_SRC_CLI_SEEDED_REPORT_H_
#define HPN_SRC_CLI_SEEDED_REPORT_H_

#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/report.h"
#include "hpn/version.h"

namespace hpn::cli {

inline nlohmann::json SeededReport(const std::vector<nlohmann::json>& per_seed, const std::vector<uint64_t>& seeds,
                                   const char* command = nullptr) {
  const nlohmann::json aggregate = AggregateRuns(per_seed);
  nlohmann::json report = aggregate["mean"];
  report.erase("seed");
  report["std"] = aggregate["std"];
  report["std"].erase("seed");
  report["per_seed"] = per_seed;
  report["seeds"] = seeds;
  if (command != nullptr) {
    report["command"] = command;
    report["hpn_version"] = HPN_VERSION_STRING;
  }
  return report;
}

}  // namespace hpn::cli

#endif  // HPN_SRC_CLI_SEEDED_REPORT_H_
