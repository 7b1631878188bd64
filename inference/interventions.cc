#include "hpn/inference/interventions.h"

#include <limits>
#include <map>
#include <numeric>

#include "hpn/atomic_file.h"
#include "hpn/internal/check.h"
#include "hpn/rng.h"

namespace hpn::inference {

namespace {

// |f(z, a) - z'|^2 of every column.
Eigen::VectorXd SquaredErrors(DynamicsView f, const Eigen::MatrixXd& states,
                              const Eigen::MatrixXd& actions, const Eigen::MatrixXd& next_states) {
  return (f.PredictBatch(states, actions) - next_states).colwise().squaredNorm().transpose();
}

double Mean(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

// Fills in the means and the ratio from the per-item errors.
InterventionRatio Finish(std::string name, const Eigen::VectorXd& errors_true, const Eigen::VectorXd& errors_intervened,
                         const std::vector<int64_t>& items) {
  InterventionRatio r;
  r.name = std::move(name);
  r.items = items;
  for (int64_t i : items) {
    r.errors_true.push_back(errors_true[i]);
    r.errors_intervened.push_back(errors_intervened[i]);
  }
  r.mse_true = Mean(r.errors_true);
  r.mse_intervened = Mean(r.errors_intervened);
  r.ratio = r.mse_intervened / r.mse_true;
  return r;
}

std::vector<int64_t> AllItems(int64_t n) {
  std::vector<int64_t> items(n);
  std::iota(items.begin(), items.end(), 0);
  return items;
}

void CheckData(const char* function, const TransitionTable& data) {
  if (data.size() < 2) hpn::internal::ThrowInvalidArgument(function, "the evaluation set needs 2 transitions.");
}

// The interventions given E's errors with the true actions (computed once per report).
InterventionRatio Shuffled(DynamicsView f, const TransitionTable& data, const Eigen::VectorXd& errors_true,
                           uint64_t seed) {
  std::vector<int64_t> perm = AllItems(data.size());
  std::mt19937_64 rng(seed);
  Shuffle(perm, rng);
  Eigen::MatrixXd shuffled(data.actions.rows(), data.size());
  for (int64_t i = 0; i < data.size(); ++i) shuffled.col(i) = data.actions.col(perm[i]);
  return Finish("shuffle", errors_true, SquaredErrors(f, data.states, shuffled, data.next_states), AllItems(data.size()));
}

InterventionRatio Mixed(DynamicsView f, const TransitionTable& data, const Eigen::VectorXd& errors_true,
                        int alternatives, uint64_t seed) {
  hpn::internal::CheckPositive("MixRatio", "alternatives", alternatives);
  std::mt19937_64 rng(seed);
  const int64_t n = data.size();
  Eigen::VectorXd mixed = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd other(data.actions.rows(), n);
  for (int k = 0; k < alternatives; ++k) {
    for (int64_t i = 0; i < n; ++i) {
      // Another item's action, never the item's own.
      const int64_t j = (i + 1 + static_cast<int64_t>(UniformIndex(rng, static_cast<uint64_t>(n - 1)))) % n;
      other.col(i) = data.actions.col(j);
    }
    mixed += SquaredErrors(f, data.states, other, data.next_states);
  }
  return Finish("mix", errors_true, mixed / alternatives, AllItems(n));
}

InterventionRatio SwappedUser(DynamicsView f, const TransitionTable& data,
                              const Eigen::VectorXd& errors_true) {
  constexpr const char* kFunction = "SwapUserRatio";
  const int64_t n = data.size();
  // Items grouped by (task, phase); the swap partner is the nearest state of another operator.
  std::map<std::pair<int, int>, std::vector<int64_t>> groups;
  for (int64_t i = 0; i < n; ++i) groups[{data.task_ids[i], data.phases[i]}].push_back(i);
  Eigen::MatrixXd swapped = data.actions;
  std::vector<int64_t> matched;
  int64_t unmatched = 0;
  for (int64_t i = 0; i < n; ++i) {
    int64_t best = -1;
    double best_distance = std::numeric_limits<double>::infinity();
    for (int64_t j : groups[{data.task_ids[i], data.phases[i]}]) {
      if (data.operator_ids[j] == data.operator_ids[i]) continue;
      const double d = (data.states.col(j) - data.states.col(i)).squaredNorm();
      if (d < best_distance) {
        best_distance = d;
        best = j;
      }
    }
    if (best < 0) {
      ++unmatched;
      continue;
    }
    swapped.col(i) = data.actions.col(best);
    matched.push_back(i);
  }
  if (matched.empty()) {
    hpn::internal::ThrowInvalidArgument(kFunction, "no transition has another operator's match on its task and phase.");
  }
  InterventionRatio r = Finish("swap_user", errors_true, SquaredErrors(f, data.states, swapped, data.next_states), matched);
  r.unmatched = unmatched;
  return r;
}

InterventionRatio Zeroed(DynamicsView f, const TransitionTable& data, const Eigen::VectorXd& errors_true) {
  return Finish("zero", errors_true,
                SquaredErrors(f, data.states, Eigen::MatrixXd::Zero(data.actions.rows(), data.size()), data.next_states),
                AllItems(data.size()));
}

Eigen::VectorXd TrueErrors(DynamicsView f, const TransitionTable& data) {
  return SquaredErrors(f, data.states, data.actions, data.next_states);
}

}  // namespace

nlohmann::json InterventionRatio::ToJson() const {
  nlohmann::json j = {{"mse_true", mse_true}, {"mse", mse_intervened}, {"ratio", ratio},
                      {"items", static_cast<int64_t>(items.size())}};
  if (name == "swap_user") j["unmatched"] = unmatched;
  return j;
}

InterventionRatio ShuffleRatio(DynamicsView f, const TransitionTable& data, uint64_t seed) {
  CheckData("ShuffleRatio", data);
  return Shuffled(f, data, TrueErrors(f, data), seed);
}

InterventionRatio MixRatio(DynamicsView f, const TransitionTable& data, int alternatives,
                           uint64_t seed) {
  CheckData("MixRatio", data);
  return Mixed(f, data, TrueErrors(f, data), alternatives, seed);
}

InterventionRatio SwapUserRatio(DynamicsView f, const TransitionTable& data) {
  CheckData("SwapUserRatio", data);
  return SwappedUser(f, data, TrueErrors(f, data));
}

InterventionRatio ZeroRatio(DynamicsView f, const TransitionTable& data) {
  CheckData("ZeroRatio", data);
  return Zeroed(f, data, TrueErrors(f, data));
}

InterventionFigures InterventionFigures::Of(const InterventionReport& r) {
  return {r.shuffle.mse_true,
          {r.shuffle.ratio, r.mix.ratio, r.swap_user.ratio, r.zero.ratio},
          {r.shuffle.mse_intervened, r.mix.mse_intervened, r.swap_user.mse_intervened, r.zero.mse_intervened},
          r.swap_user.mse_true,
          r.swap_user.unmatched,
          static_cast<int64_t>(r.shuffle.items.size())};
}

void InterventionReport::WriteItemsCsv(const std::string& path) const {
  WriteTextFileAtomically(path, [&](std::ostream& out) {
    out << "intervention,item,error_true,error_intervened\n";
    for (const InterventionRatio* r : {&shuffle, &mix, &swap_user, &zero}) {
      for (size_t k = 0; k < r->items.size(); ++k) {
        out << r->name << "," << r->items[k] << "," << r->errors_true[k] << "," << r->errors_intervened[k] << "\n";
      }
    }
  });
}

InterventionReport RunInterventions(DynamicsView f, const TransitionTable& data,
                                    const InterventionOptions& options) {
  CheckData("RunInterventions", data);
  const Eigen::VectorXd errors_true = TrueErrors(f, data);
  InterventionReport r;
  r.shuffle = Shuffled(f, data, errors_true, options.seed);
  r.mix = Mixed(f, data, errors_true, options.mix_alternatives, DeriveSeed(options.seed, 1));
  r.swap_user = SwappedUser(f, data, errors_true);
  r.zero = Zeroed(f, data, errors_true);
  return r;
}

}  // namespace hpn::inference
