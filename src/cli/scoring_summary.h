// The printed table of a reverse-scoring report (hpn score, hpn demo): every figure with
// its std over seeds (and what the seeds redrew), its interval where the report has one,
// the baselines beside the figures, and each generator alone.
#ifndef HPN_SRC_CLI_SCORING_SUMMARY_H_
#define HPN_SRC_CLI_SCORING_SUMMARY_H_

#include <cstdio>

#include <nlohmann/json.hpp>

namespace hpn::cli {

// A figure undefined for the data prints "n/a". Warns (on the same stream) when
// physics_calibration is below 0.9: f's noise model does not fit the scored data.
void PrintScoringSummary(std::FILE* out, const nlohmann::json& report);

}  // namespace hpn::cli

#endif  // HPN_SRC_CLI_SCORING_SUMMARY_H_
