// hpn/inference/interventions.h: physics-facing readouts (docs/method.md §3).
//
// For a trained f and an evaluation set E, MSE_true = mean |f(z, a) - z'|^2; each
// intervention replaces the action at fixed z and reports MSE_x / MSE_true:
//
//   shuffle    a permutation of E's actions (seeded)
//   mix        the mean error over `alternatives` other actions of E per item (seeded)
//   swap_user  another operator's action on the same task and phase, taken at the
//              nearest matched state (Euclidean in z); items without such a match are
//              left out of both means and counted in `unmatched`
//   zero       a = 0 (idle drift)
//
// Every result keeps its per-item errors, so a report can list them.
//
//   InterventionReport r = RunInterventions(f, test.Flatten(), {});
//   r.shuffle.ratio;   r.ToJson()["ratios"]["swap_user"];
#ifndef HPN_INFERENCE_INTERVENTIONS_H_
#define HPN_INFERENCE_INTERVENTIONS_H_

#include <cstdint>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/dataset.h"
#include "hpn/inference/model_concepts.h"
#include "hpn/internal/json_fields.h"

namespace hpn::inference {

struct InterventionRatio {
  std::string name;
  double mse_true = 0.0;
  double mse_intervened = 0.0;
  double ratio = 0.0;                    // mse_intervened / mse_true
  std::vector<int64_t> items;            // columns of E that were scored
  std::vector<double> errors_true;       // |f(z, a) - z'|^2 per scored item
  std::vector<double> errors_intervened;
  int64_t unmatched = 0;                 // swap_user: items with no other operator's match

  nlohmann::json ToJson() const;         // the figures, without the per-item records
};

// Throws std::invalid_argument for fewer than 2 transitions.
InterventionRatio ShuffleRatio(DynamicsView dynamics, const TransitionTable& data, uint64_t seed);
InterventionRatio MixRatio(DynamicsView dynamics, const TransitionTable& data, int alternatives,
                           uint64_t seed);
// Throws std::invalid_argument if no item has a match (e.g. a single operator).
InterventionRatio SwapUserRatio(DynamicsView dynamics, const TransitionTable& data);
InterventionRatio ZeroRatio(DynamicsView dynamics, const TransitionTable& data);

struct InterventionOptions {
  int mix_alternatives = 8;
  uint64_t seed = 0;
};

struct InterventionReport;

// A report's figures without the per-item records, as its record holds them.
struct InterventionFigures {
  struct ByIntervention {
    double shuffle = 0.0, mix = 0.0, swap_user = 0.0, zero = 0.0;

    HPN_JSON_FIELDS(ByIntervention, shuffle, mix, swap_user, zero)
  };
  double mse_true = 0.0;     // f with the recorded actions (shuffle's items: all of E)
  ByIntervention ratios;     // MSE_x / MSE_true
  ByIntervention mse;        // MSE_x
  double swap_user_mse_true = 0.0;  // over swap_user's matched items
  int64_t swap_user_unmatched = 0;
  int64_t items = 0;

  static InterventionFigures Of(const InterventionReport& report);
  HPN_JSON_FIELDS(InterventionFigures, mse_true, ratios, mse, swap_user_mse_true, swap_user_unmatched, items)
};

struct InterventionReport {
  InterventionRatio shuffle, mix, swap_user, zero;

  nlohmann::json ToJson() const { return hpn::internal::FieldsToJson(InterventionFigures::Of(*this)); }
  // One row per item and intervention: intervention, item, error_true, error_intervened.
  void WriteItemsCsv(const std::string& path) const;
};

InterventionReport RunInterventions(DynamicsView dynamics, const TransitionTable& data,
                                    const InterventionOptions& options);

}  // namespace hpn::inference

#endif  // HPN_INFERENCE_INTERVENTIONS_H_
