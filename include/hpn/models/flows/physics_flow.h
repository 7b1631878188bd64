// hpn/models/flows/physics_flow.h: conditional flows of the next state (docs/method.md §5).
//
// The flow's data point is the state change y = z' - z; its condition is
//   physics    c = [z; a]   -> p(z' | z, a), the physics flow
//   entangled  c = [z; u]   -> p(z' | z, u), the flow a model without the habit split learns
// Both are normalised on the training transitions and trained by flow matching (icfm by
// default: OT pairing would make x0 depend on c). FlowConditionsOf gives the c a table
// provides for a conditioning, in data units.
//
//   PhysicsFlowOptions options;
//   FlowModel flow = FitPhysicsFlow(train, options);
//   double ratio = CfmShuffleRatio(flow, heldout, options.training.sigma, 0).ratio;
#ifndef HPN_MODELS_PHYSICS_FLOW_H_
#define HPN_MODELS_PHYSICS_FLOW_H_

#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/internal/enum_names.h"
#include "hpn/dataset.h"
#include "hpn/models/flows/flow_matching.h"
#include "hpn/models/flows/flow_model.h"

namespace hpn::models {

enum class FlowConditioning { kPhysics, kEntangled };
HPN_ENUM_NAMES(FlowConditioning, ParseFlowConditioning, "conditioning", {FlowConditioning::kPhysics, "physics"}, {FlowConditioning::kEntangled, "entangled"})

struct PhysicsFlowOptions {
  FlowConditioning conditioning = FlowConditioning::kPhysics;
  std::vector<int> hidden = {128, 128};
  Activation activation = Activation::kSelu;
  FlowMatchingOptions training = DefaultTraining();

  // icfm, sigma 0.01 (the physics is nearly deterministic: a wide path would blur it),
  // 6000 iterations of batch 256.
  static FlowMatchingOptions DefaultTraining();
  nlohmann::json ToJson() const;
};

// [z; a] or [z; u] of every transition.
Eigen::MatrixXd FlowConditionsOf(const TransitionTable& table, FlowConditioning conditioning);

// An untrained flow for `train`: normalisers fitted, weights drawn from the training seed.
// Throws std::invalid_argument for fewer than 2 transitions.
FlowModel MakePhysicsFlow(const TransitionTable& train, const PhysicsFlowOptions& options);
// MakePhysicsFlow, then flow matching on the table.
FlowModel FitPhysicsFlow(const TransitionTable& train, const PhysicsFlowOptions& options);

// Draws of flow-matching pairs from fixed samples (with replacement): x1 = the normalised
// targets, c = the normalised conditions, x0 ~ the flow's source. A physics flow's targets
// are a table's state changes (the second constructor); a flow habit's are the actions,
// conditioned on [z; u] (models/habits/habit_model.h).
class SampleFlowData : public FlowMatchingData {
 public:
  // Targets and conditions in data units, one column per sample; the flow must outlive this object.
  SampleFlowData(const FlowModel& flow, const Eigen::MatrixXd& targets, const Eigen::MatrixXd& conditions);
  SampleFlowData(const TransitionTable& table, const FlowModel& flow, FlowConditioning conditioning);
  void Draw(int count, std::mt19937_64& rng, Eigen::MatrixXd* x0, Eigen::MatrixXd* x1, Eigen::MatrixXd* c) override;

 private:
  const FlowModel& flow_;
  Eigen::MatrixXd targets_, conditions_;  // normalised, one column per transition
};

// Experiment (b): the flow's CFM loss on `data` with the true actions against the same
// draws (x0, t, eps, seeded) with the actions permuted across transitions.
struct CfmShuffle {
  double loss_true = 0.0;
  double loss_shuffled = 0.0;
  double ratio = 0.0;  // shuffled / true

  nlohmann::json ToJson() const;
};
// Throws std::invalid_argument for fewer than 2 transitions or a flow that is not a
// physics flow of the table's dimensions.
CfmShuffle CfmShuffleRatio(const FlowModel& flow, const TransitionTable& data, double sigma, uint64_t seed);

}  // namespace hpn::models

#endif  // HPN_MODELS_PHYSICS_FLOW_H_
