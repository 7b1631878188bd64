// hpn/inference/multistep.h: the multistep readout of docs/method.md §3.
//
// From z_t of an evaluation episode, f is unrolled H steps, z_{k+1} = f(z_k, a_k), once with
// the episode's own actions a_t .. a_{t+H-1} and once with the action sequence of another
// window (another episode's or another start's, seeded); the error at the horizon is
// |z_hat_{t+H} - z_{t+H}|^2. The ratio at H is mean shuffled / mean true. The paper sees it
// grow with H (1.9 / 7.3 / 13.7 at H = 1, 5, 10).
//
//   MultistepResult r = MultistepRatios(f, test, {{1, 5, 10}, 2000, 0});
#ifndef HPN_INFERENCE_MULTISTEP_H_
#define HPN_INFERENCE_MULTISTEP_H_

#include <cstdint>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/dataset.h"
#include "hpn/inference/model_concepts.h"
#include "hpn/internal/json_fields.h"

namespace hpn::inference {

struct MultistepOptions {
  std::vector<int> horizons = {1, 5, 10};
  int max_windows = 2000;   // windows per horizon, drawn without replacement (seeded)
  uint64_t seed = 0;
};

struct MultistepHorizon {
  int horizon = 0;
  int64_t windows = 0;
  double mse_true = 0.0;
  double mse_shuffled = 0.0;
  double ratio = 0.0;
  // Per window: where it starts and its errors at the horizon.
  std::vector<int> episodes;
  std::vector<int64_t> starts;
  std::vector<double> errors_true, errors_shuffled;
};

struct MultistepResult;

// A result's figures by horizon (its decimal), as its record has them.
struct MultistepFigures {
  std::vector<int> horizons;
  std::map<std::string, double> ratios;  // shuffled / true
  std::map<std::string, double> mse_true;
  std::map<std::string, double> mse_shuffled;
  std::map<std::string, int64_t> windows;

  static MultistepFigures Of(const MultistepResult& result);
  HPN_JSON_FIELDS(MultistepFigures, horizons, ratios, mse_true, mse_shuffled, windows)
};

struct MultistepResult {
  std::vector<MultistepHorizon> horizons;
  nlohmann::json ToJson() const { return hpn::internal::FieldsToJson(MultistepFigures::Of(*this)); }
};

// Throws std::invalid_argument for a horizon below 1 or longer than every episode.
MultistepResult MultistepRatios(DynamicsView dynamics, const Dataset& data,
                                const MultistepOptions& options);

}  // namespace hpn::inference

#endif  // HPN_INFERENCE_MULTISTEP_H_
