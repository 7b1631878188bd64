// hpn/inference/fingerprint.h: the operator fingerprint of docs/method.md §3.
//
// Residuals r_t = a_t - pi(z_t, u_t) of a pooled policy pi (a pooled habit model asked for
// "any operator") are averaged per episode and task phase; the per-phase means, stacked
// and standardised, are an episode's fingerprint. Each episode's operator is predicted
// by the nearest operator centroid of the other episodes (leave one episode out). Two
// baselines: `majority`, the share of the most frequent operator, and `scramble`, the
// same classifier after the phase blocks are permuted across episodes within each phase
// (seeded), which keeps every phase's marginal and breaks who produced what.
//
//   FingerprintResult r = OperatorFingerprint(pooled, test, 0);   // r.accuracy vs r.majority
#ifndef HPN_INFERENCE_FINGERPRINT_H_
#define HPN_INFERENCE_FINGERPRINT_H_

#include <cstdint>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/dataset.h"
#include "hpn/inference/model_concepts.h"
#include "hpn/internal/json_fields.h"

namespace hpn::inference {

struct FingerprintResult {
  double accuracy = 0.0;
  double majority = 0.0;
  double scramble = 0.0;
  int64_t episodes = 0;
  int phases = 0;
  std::vector<int> predicted;  // per episode, in the dataset's order; not in the record

  // The record: accuracy, majority, scramble, episodes, phases.
  HPN_JSON_FIELDS(FingerprintResult, accuracy, majority, scramble, episodes, phases)
  nlohmann::json ToJson() const { return hpn::internal::FieldsToJson(*this); }
};

// The policy is `pooled`'s kAnyOperator prior (a per-operator HabitModel has none and throws).
// Throws std::invalid_argument if dimensions disagree, or
// fewer than two operators have an episode.
FingerprintResult OperatorFingerprint(HabitsView pooled, const Dataset& data, uint64_t seed);

}  // namespace hpn::inference

#endif  // HPN_INFERENCE_FINGERPRINT_H_
