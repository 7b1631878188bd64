#include "hpn/models/flows/flow_model.h"

#include <cmath>
#include <numbers>

#include "hpn/densities/diagonal_gaussian.h"
#include "hpn/internal/check.h"
#include "hpn/rng.h"

namespace hpn::models {

FlowModel MakeFlowModel(const VelocityFieldSpec& spec, ToyDistribution source, std::mt19937_64& rng) {
  if (source == ToyDistribution::kMoons) {
    hpn::internal::ThrowInvalidArgument("MakeFlowModel", "the moons have no density and cannot be a source.");
  }
  if (source == ToyDistribution::kEightGaussians && spec.state_dim != 2) {
    hpn::internal::ThrowInvalidArgument("MakeFlowModel", "the 8-Gaussian source is 2-D only.");
  }
  FlowModel flow;
  flow.field = VelocityField(spec, rng);
  flow.source = source;
  flow.state = Normalizer::Identity(spec.state_dim);
  flow.condition = Normalizer::Identity(spec.condition_dim);
  return flow;
}

Eigen::MatrixXd SampleSource(const FlowModel& flow, int count, std::mt19937_64& rng) {
  if (flow.source == ToyDistribution::kEightGaussians) return SampleToy(flow.source, count, rng);
  hpn::internal::CheckPositive("SampleSource", "count", count);
  return Eigen::MatrixXd::NullaryExpr(flow.field.state_dim(), count, [&] { return StandardNormal(rng); });
}

double SourceLogDensity(const FlowModel& flow, const Eigen::VectorXd& x) {
  if (flow.source == ToyDistribution::kEightGaussians) return ToyLogDensity(flow.source, x);
  return densities::DiagonalGaussian(Eigen::VectorXd::Ones(x.size())).LogDensity(x);
}

}  // namespace hpn::models
