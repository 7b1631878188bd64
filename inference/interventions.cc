#include "hpn/inference/interventions.h"

#include <numeric>

#include "hpn/internal/check.h"
#include "hpn/rng.h"

namespace hpn::inference {

InterventionRatio ShuffleRatio(const models::DynamicsModel& dynamics, const TransitionTable& data,
                               uint64_t seed) {
  if (data.size() < 2) {
    hpn::internal::ThrowInvalidArgument("ShuffleRatio", "the evaluation set needs 2 transitions.");
  }
  std::vector<int64_t> perm(data.size());
  std::iota(perm.begin(), perm.end(), 0);
  std::mt19937_64 rng(seed);
  Shuffle(perm, rng);
  Eigen::MatrixXd shuffled(data.actions.rows(), data.size());
  for (int64_t i = 0; i < data.size(); ++i) shuffled.col(i) = data.actions.col(perm[i]);
  InterventionRatio r;
  r.mse_true = dynamics.MeanSquaredError(data.states, data.actions, data.next_states);
  r.mse_intervened = dynamics.MeanSquaredError(data.states, shuffled, data.next_states);
  r.ratio = r.mse_intervened / r.mse_true;
  return r;
}

}  // namespace hpn::inference
