// hpn/studies/scoring_option_table.h: the reverse-scoring options a user sets, as one
// table (name, help, where the value goes). The tool's flags (`hpn score`, `hpn demo`,
// the operator readouts) and Python's keyword arguments (`hpn.score`,
// `hpn.draw_candidates`) are both made from it, so they name, default and check the same
// values.
//
//   ScoringTargets to{&options, &intervals, &generators, &precision};
//   for (const ScoringOption& o : ScoringOptionTable()) if (o.In(to)) ...;   // bind, or set
//   ApplyScoringOptions(to);                                                // parse and validate
#ifndef HPN_STUDIES_SCORING_OPTION_TABLE_H_
#define HPN_STUDIES_SCORING_OPTION_TABLE_H_

#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/inference/reverse_scorer.h"
#include "hpn/models/habits/habit_model.h"
#include "hpn/studies/scoring_intervals.h"

namespace hpn::studies {

// The candidate generators and the network precision a scoring run uses unless told
// otherwise, as the table's text values.
inline constexpr const char* kDefaultGenerators = "dataset,shuffled,feasible";
inline constexpr const char* kDefaultPrecision = "float64";

// Where the table's values go. The generators and the precision stay text until
// ApplyScoringOptions parses them; a null `intervals` or `precision` leaves out those rows
// (a study without intervals, or without the batched evaluation's knobs).
struct ScoringTargets {
  inference::ReverseScoringOptions* options = nullptr;
  IntervalOptions* intervals = nullptr;
  std::string* generators = nullptr;
  std::string* precision = nullptr;
};

enum class ScoringOptionGroup { kScoring, kIntervals, kBatch };

struct ScoringOption {
  const char* name;   // the flag's name ("ambiguity-scale"); Python's keyword has '_' for '-'
  const char* help;
  const char* field;  // the library's name for the value where it differs ("num_candidates"), else ""
  ScoringOptionGroup group;
  std::variant<int* (*)(const ScoringTargets&), double* (*)(const ScoringTargets&),
               std::string* (*)(const ScoringTargets&)>
      target;

  // Whether `to` holds this row's value.
  bool In(const ScoringTargets& to) const {
    return group == ScoringOptionGroup::kScoring || (group == ScoringOptionGroup::kIntervals && to.intervals) ||
           (group == ScoringOptionGroup::kBatch && to.precision);
  }
};

const std::vector<ScoringOption>& ScoringOptionTable();

// Parses the generators (and the precision, where given) into *options and validates
// the options and intervals. Throws std::invalid_argument / std::domain_error naming the
// value.
void ApplyScoringOptions(const ScoringTargets& to);

// What a scoring report's config says of its habit models and state prior (hpn score
// and Python's hpn.score write the same keys).
void RecordScoringModels(nlohmann::json& config, const models::HabitModel& habits, const models::HabitModel* pooled,
                         const std::string& state_prior_path);

}  // namespace hpn::studies

#endif  // HPN_STUDIES_SCORING_OPTION_TABLE_H_
