// Reverse scoring over several seeds, shared by `hpn score` and `hpn demo`: one run per
// seed (different targets and candidates, same models), then mean and std per figure.
#ifndef HPN_SRC_CLI_SCORING_H_
#define HPN_SRC_CLI_SCORING_H_

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/inference/reverse_scorer.h"

namespace hpn::cli {

struct SeededScoring {
  nlohmann::json report;                          // mean figures, "std", "per_seed"
  std::vector<inference::ReverseScoringResult> runs;
};

// `label` names the progress bar; quiet turns it off.
SeededScoring ScoreOverSeeds(const models::DynamicsModel& dynamics, const models::HabitModel& habits,
                             const models::HabitModel* pooled, const Dataset& test,
                             inference::ReverseScoringOptions options,
                             const std::vector<uint64_t>& seeds, bool quiet);

// One row per trial and seed.
void WriteTrialsCsv(const SeededScoring& scoring, const std::vector<uint64_t>& seeds,
                    const std::string& path);

// "0,1,2" -> {0, 1, 2}.
std::vector<uint64_t> ParseSeeds(const std::string& command, const std::string& text);

}  // namespace hpn::cli

#endif  // HPN_SRC_CLI_SCORING_H_
