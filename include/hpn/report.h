// hpn/report.h: JSON reports (docs/method.md §8) and dataset summaries.
//
// A report is a JSON object with stable keys, the configuration and the seed that made
// it. Reports are written atomically (hpn/atomic_file.h), keys sorted, two-space indent,
// so the same run gives the same bytes.
#ifndef HPN_REPORT_H_
#define HPN_REPORT_H_

#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/dataset.h"
#include "hpn/statistics.h"

namespace hpn {

// Writes `report` to `path` atomically. Throws DatasetError (kIo) on failure, and
// std::domain_error if the report holds a NaN or Inf (JSON cannot), naming its key.
void WriteJsonReport(const nlohmann::json& report, const std::filesystem::path& path);

// Mean and sample standard deviation over runs of every number in a list of reports of
// the same shape: {"mean": <same shape>, "std": <same shape>}. With one run every std is
// null (undefined, not 0). An integer that every run shares (a count) is kept as it is,
// with no std entry, and so are labels (strings, flags: null where the runs disagree)
// and objects or arrays made only of those; a number missing or null in any run is null.
// Throws std::invalid_argument for an empty list.
nlohmann::json AggregateRuns(const std::vector<nlohmann::json>& runs);

// Counts per operator and task and action statistics per operator, with at least the
// keys num_operators, num_tasks, num_episodes, num_transitions (`hpn info --json`).
nlohmann::json SummarizeDataset(const Dataset& dataset);

// The summary as a few aligned text tables, for a terminal.
std::string FormatDatasetSummary(const nlohmann::json& summary);

}  // namespace hpn

#endif  // HPN_REPORT_H_
