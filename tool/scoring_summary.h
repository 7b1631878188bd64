// The printed table of a reverse-scoring report (hpn score, hpn demo): every figure with
// its std over seeds (and what the seeds redrew), its interval where the report has one,
// the baselines beside the figures, and each generator alone.
#ifndef HPN_SRC_CLI_SCORING_SUMMARY_H_
#define HPN_SRC_CLI_SCORING_SUMMARY_H_

#include <cstdio>

#include <nlohmann/json.hpp>

namespace hpn::cli {

// A figure undefined for the data prints "n/a".
void PrintScoringSummary(std::FILE* out, const nlohmann::json& report);

// The report's warnings[] (the calibration guard), one line each on stderr as
// "hpn <command>: warning: ...", whether or not the run is quiet.
void PrintReportWarnings(const nlohmann::json& report);

}  // namespace hpn::cli

#endif  // HPN_SRC_CLI_SCORING_SUMMARY_H_
