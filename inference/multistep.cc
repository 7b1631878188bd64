#include "hpn/inference/multistep.h"

#include <string>

#include "hpn/internal/check.h"
#include "hpn/rng.h"

namespace hpn::inference {

MultistepFigures MultistepFigures::Of(const MultistepResult& result) {
  MultistepFigures f;
  for (const MultistepHorizon& h : result.horizons) {
    const std::string key = std::to_string(h.horizon);
    f.horizons.push_back(h.horizon);
    f.ratios[key] = h.ratio;
    f.mse_true[key] = h.mse_true;
    f.mse_shuffled[key] = h.mse_shuffled;
    f.windows[key] = h.windows;
  }
  return f;
}

namespace {

struct Window {
  int episode = 0;
  int64_t start = 0;
};

// z_hat after unrolling f over `steps` actions from `state`, for a batch of windows.
Eigen::MatrixXd Unroll(DynamicsView f, Eigen::MatrixXd states,
                       const std::vector<Eigen::MatrixXd>& actions_per_step) {
  for (const Eigen::MatrixXd& actions : actions_per_step) states = f.PredictBatch(states, actions);
  return states;
}

}  // namespace

MultistepResult MultistepRatios(DynamicsView f, const Dataset& data, const MultistepOptions& options) {
  constexpr const char* kFunction = "MultistepRatios";
  hpn::internal::CheckPositive(kFunction, "max_windows", options.max_windows);
  MultistepResult result;
  for (size_t h_index = 0; h_index < options.horizons.size(); ++h_index) {
    const int h = options.horizons[h_index];
    hpn::internal::CheckPositive(kFunction, "horizon", h);
    std::vector<Window> windows;
    for (int e = 0; e < static_cast<int>(data.episodes.size()); ++e) {
      const int64_t steps = data.episodes[e].num_transitions();
      for (int64_t t = 0; t + h <= steps; ++t) windows.push_back({e, t});
    }
    if (windows.size() < 2) {
      hpn::internal::ThrowInvalidArgument(kFunction, "no episode is long enough for horizon " + std::to_string(h) + ".");
    }
    std::mt19937_64 rng(DeriveSeed(options.seed, h_index));
    Shuffle(windows, rng);
    if (static_cast<int64_t>(windows.size()) > options.max_windows) windows.resize(options.max_windows);
    const int64_t n = static_cast<int64_t>(windows.size());
    // Each window's donor: another window of the list (a cyclic shift of a shuffled list).
    const Episode& first = data.episodes[windows[0].episode];
    const int dz = static_cast<int>(first.states.rows()), da = static_cast<int>(first.actions.rows());
    Eigen::MatrixXd start(dz, n), target(dz, n);
    std::vector<Eigen::MatrixXd> own(h, Eigen::MatrixXd(da, n)), donor(h, Eigen::MatrixXd(da, n));
    for (int64_t i = 0; i < n; ++i) {
      const Episode& e = data.episodes[windows[i].episode];
      const Window& d = windows[(i + 1) % n];
      const Episode& de = data.episodes[d.episode];
      start.col(i) = e.states.col(windows[i].start);
      target.col(i) = e.next_states.col(windows[i].start + h - 1);
      for (int k = 0; k < h; ++k) {
        own[k].col(i) = e.actions.col(windows[i].start + k);
        donor[k].col(i) = de.actions.col(d.start + k);
      }
    }
    MultistepHorizon r;
    r.horizon = h;
    r.windows = n;
    const Eigen::VectorXd errors_true = (Unroll(f, start, own) - target).colwise().squaredNorm().transpose();
    const Eigen::VectorXd errors_shuffled = (Unroll(f, start, donor) - target).colwise().squaredNorm().transpose();
    r.mse_true = errors_true.mean();
    r.mse_shuffled = errors_shuffled.mean();
    r.errors_true.assign(errors_true.data(), errors_true.data() + n);
    r.errors_shuffled.assign(errors_shuffled.data(), errors_shuffled.data() + n);
    for (const Window& window : windows) {
      r.episodes.push_back(window.episode);
      r.starts.push_back(window.start);
    }
    r.ratio = r.mse_shuffled / r.mse_true;
    result.horizons.push_back(r);
  }
  return result;
}

}  // namespace hpn::inference
