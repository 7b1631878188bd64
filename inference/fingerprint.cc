#include "hpn/inference/fingerprint.h"

#include <algorithm>
#include <limits>
#include <map>
#include <numeric>

#include "hpn/internal/check.h"
#include "hpn/rng.h"
#include "hpn/statistics.h"

namespace hpn::inference {

namespace {

// Leave-one-out nearest-centroid accuracy of the columns of `features` (one per episode).
double LeaveOneOutAccuracy(const Eigen::MatrixXd& features, const std::vector<int>& labels, int num_labels,
                           std::vector<int>* predicted) {
  const int64_t n = features.cols();
  Eigen::MatrixXd sums = Eigen::MatrixXd::Zero(features.rows(), num_labels);
  Eigen::VectorXd counts = Eigen::VectorXd::Zero(num_labels);
  for (int64_t i = 0; i < n; ++i) {
    sums.col(labels[i]) += features.col(i);
    counts[labels[i]] += 1.0;
  }
  int correct = 0;
  if (predicted) predicted->assign(n, -1);
  for (int64_t i = 0; i < n; ++i) {
    int best = -1;
    double best_distance = std::numeric_limits<double>::infinity();
    for (int k = 0; k < num_labels; ++k) {
      const double count = counts[k] - (labels[i] == k ? 1.0 : 0.0);
      if (count <= 0.0) continue;
      Eigen::VectorXd centroid = sums.col(k);
      if (labels[i] == k) centroid -= features.col(i);  // leave the episode itself out
      centroid /= count;
      const double d = (features.col(i) - centroid).squaredNorm();
      if (d < best_distance) {
        best_distance = d;
        best = k;
      }
    }
    correct += best == labels[i];
    if (predicted) (*predicted)[i] = best;
  }
  return static_cast<double>(correct) / static_cast<double>(n);
}

}  // namespace

FingerprintResult OperatorFingerprint(HabitsView pooled, const Dataset& data, uint64_t seed) {
  constexpr const char* kFunction = "OperatorFingerprint";
  int phases = 0;
  for (const Episode& e : data.episodes) {
    for (int p : e.phases) phases = std::max(phases, p + 1);
  }
  const int64_t n = static_cast<int64_t>(data.episodes.size());
  const int da = pooled.action_dim();
  Eigen::MatrixXd features = Eigen::MatrixXd::Zero(static_cast<int64_t>(phases) * da, n);
  std::vector<int> labels(n);
  for (int64_t i = 0; i < n; ++i) {
    const Episode& e = data.episodes[i];
    hpn::internal::CheckSizeMatch(kFunction, "an episode's action_dim", e.actions.rows(), "the habit model's", da);
    labels[i] = e.operator_id;
    const Eigen::MatrixXd residual = e.actions - pooled.PredictBatch(kAnyOperator, e.states, e.commands);
    Eigen::VectorXd count = Eigen::VectorXd::Zero(phases);
    for (int64_t t = 0; t < residual.cols(); ++t) {
      features.col(i).segment(static_cast<int64_t>(e.phases[t]) * da, da) += residual.col(t);
      count[e.phases[t]] += 1.0;
    }
    for (int p = 0; p < phases; ++p) {
      if (count[p] > 0) features.col(i).segment(static_cast<int64_t>(p) * da, da) /= count[p];
    }
  }
  std::map<int, int> per_operator;
  for (int l : labels) ++per_operator[l];
  if (per_operator.size() < 2) hpn::internal::ThrowInvalidArgument(kFunction, "needs episodes of at least two operators.");
  // Standardise every feature across episodes, so no joint dominates the distance.
  const RowMoments moments = RowMeanAndPopulationStd(features);
  const Eigen::VectorXd scale = moments.std.cwiseMax(1e-12);
  features = ((features.colwise() - moments.mean).array().colwise() / scale.array()).matrix();

  const int num_labels = per_operator.rbegin()->first + 1;
  FingerprintResult r;
  r.episodes = n;
  r.phases = phases;
  r.accuracy = LeaveOneOutAccuracy(features, labels, num_labels, &r.predicted);
  int most = 0;
  for (const auto& [op, count] : per_operator) most = std::max(most, count);
  r.majority = static_cast<double>(most) / static_cast<double>(n);
  // Scramble: within each phase, the blocks go to a permutation of the episodes.
  std::mt19937_64 rng(seed);
  Eigen::MatrixXd scrambled = features;
  for (int p = 0; p < phases; ++p) {
    std::vector<int64_t> perm(n);
    std::iota(perm.begin(), perm.end(), 0);
    Shuffle(perm, rng);
    for (int64_t i = 0; i < n; ++i) {
      scrambled.col(i).segment(static_cast<int64_t>(p) * da, da) = features.col(perm[i]).segment(static_cast<int64_t>(p) * da, da);
    }
  }
  r.scramble = LeaveOneOutAccuracy(scrambled, labels, num_labels, nullptr);
  return r;
}

}  // namespace hpn::inference
