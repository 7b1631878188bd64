// hpn/models/flows/flow_model.h: a trained flow with its coordinates and source (docs/method.md §5).
//
// The field lives in normalised units: a data point y maps to the flow state
// x = (y - state.mean) / state.scale, a condition to (c - condition.mean) / condition.scale.
// The source p0 is N(0, I) (any dimension) or, for 2-D toys, the 8 Gaussians. A physics
// flow has y = z' - z and c = [z; a], so log p(z' | z, a) = log p_x(x) - sum log scale.
//
//   FlowModel flow = MakeFlowModel(spec, ToyDistribution::kStandardNormal, rng);
//   Eigen::MatrixXd x0 = SampleSource(flow, 2000, rng);
#ifndef HPN_MODELS_FLOW_MODEL_H_
#define HPN_MODELS_FLOW_MODEL_H_

#include <filesystem>
#include <random>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "hpn/models/networks/normalizer.h"
#include "hpn/models/flows/toy_distributions.h"
#include "hpn/models/flows/velocity_field.h"

namespace hpn::models {

struct FlowModel {
  VelocityField field;
  ToyDistribution source = ToyDistribution::kStandardNormal;  // never kMoons
  Normalizer state;       // data units -> flow state
  Normalizer condition;   // data units -> field condition (0 dims if unconditional)
};

// A fresh field with identity normalisers. Throws std::invalid_argument for a moons
// source or an 8-Gaussian source outside 2-D.
FlowModel MakeFlowModel(const VelocityFieldSpec& spec, ToyDistribution source, std::mt19937_64& rng);

// d x count draws of p0, in the flow's state units.
Eigen::MatrixXd SampleSource(const FlowModel& flow, int count, std::mt19937_64& rng);
// log p0(x) for a flow state x.
double SourceLogDensity(const FlowModel& flow, const Eigen::VectorXd& x);

// Saved as {"hpn_model": "flow", "format_version", "spec", "source", "state_normalizer",
// "condition_normalizer", "parameters", "training"}; atomic, round-trips bit for bit.
// Loading throws hpn::DatasetError naming the file and field as the other model files do.
void SaveFlowModel(const FlowModel& flow, const nlohmann::json& training, const std::filesystem::path& path);
FlowModel LoadFlowModel(const std::filesystem::path& path);

}  // namespace hpn::models

#endif  // HPN_MODELS_FLOW_MODEL_H_
