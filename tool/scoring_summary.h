// The printed table of reverse scoring (hpn score, hpn demo): every figure with its std
// over seeds (and what the seeds redrew), its interval where it has one, the baselines
// beside the figures, and each generator alone, read from the typed runs.
#ifndef HPN_TOOL_SCORING_SUMMARY_H_
#define HPN_TOOL_SCORING_SUMMARY_H_

#include <cstdio>

#include <nlohmann/json.hpp>

#include "hpn/studies/reverse_scoring_study.h"

namespace hpn::cli {

// A figure undefined for the data prints "n/a".
void PrintScoringSummary(std::FILE* out, const studies::ScoringRuns& scoring);

// The report's warnings[] (the calibration guard), one line each on stderr as
// "hpn <command>: warning: ...", whether or not the run is quiet.
void PrintReportWarnings(const nlohmann::json& report);

}  // namespace hpn::cli

#endif  // HPN_TOOL_SCORING_SUMMARY_H_
