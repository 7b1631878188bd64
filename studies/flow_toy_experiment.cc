#include "hpn/studies/flow_toy_experiment.h"

#include <chrono>

#include "hpn/models/flows/flow_sampling.h"
#include "hpn/internal/check.h"
#include "hpn/models/flows/optimal_transport.h"
#include "hpn/rng.h"

namespace hpn::studies {

namespace {

constexpr uint64_t kEvaluationStream = 10000;  // evaluation draws apart from training's

}  // namespace

void FlowToyOptions::Validate() const {
  constexpr const char* kFunction = "FlowToyOptions";
  if (source == models::ToyDistribution::kMoons) {
    hpn::internal::ThrowInvalidArgument(kFunction, "source", "is moons, but must be standard_normal or 8gaussians.");
  }
  hpn::internal::CheckPositive(kFunction, "width", width);
  hpn::internal::CheckPositive(kFunction, "eval_samples", eval_samples);
  training.Validate();
  ode.Validate();
}

nlohmann::json FlowToyOptions::ToJson() const {
  return {{"source", models::ToString(source)},
          {"target", models::ToString(target)},
          {"network", {{"hidden", {width, width, width}}, {"activation", "selu"}}},
          {"training", training.ToJson()},
          {"eval_samples", eval_samples},
          {"ode", {{"method", ToString(ode.method)}, {"rtol", ode.rtol}, {"atol", ode.atol}}}};
}

FlowToyFigures FlowToyFigures::Of(const FlowToyResult& r) {
  FlowToyFigures f;
  f.w2 = r.w2;
  f.nfe = r.sampling.rhs_evaluations;
  f.iterations_per_second = r.training.iterations_per_second;
  f.plan_ms = r.training.iterations > 0 ? 1e3 * r.training.plan_seconds / r.training.iterations : 0.0;
  f.final_loss = r.training.final_loss;
  f.sampling_seconds = r.sampling_seconds;
  f.sampling = r.sampling;
  f.training = r.training;
  return f;
}

nlohmann::json FlowToyResult::ToJson() const { return hpn::internal::FieldsToJson(FlowToyFigures::Of(*this)); }

FlowToyResult RunFlowToy(const FlowToyOptions& options) {
  options.Validate();
  const uint64_t seed = options.training.seed;
  std::mt19937_64 init_rng(DeriveSeed(seed, 1));
  FlowToyResult result;
  result.flow = models::MakeFlowModel({2, 0, {options.width, options.width, options.width}, models::Activation::kSelu},
                                      options.source, init_rng);
  models::ToyFlowData data(options.source, options.target);
  result.training = models::TrainFlowMatching(&result.flow.field, data, options.training);

  std::mt19937_64 eval_rng(DeriveSeed(seed, kEvaluationStream));
  result.source_samples = models::SampleToy(options.source, options.eval_samples, eval_rng);
  const auto start = std::chrono::steady_clock::now();
  result.sampling = models::SampleFlow(result.flow, result.source_samples, Eigen::MatrixXd(0, options.eval_samples),
                               options.ode, &result.samples, options.trajectory_times, &result.trajectory);
  result.sampling_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!result.sampling.success) {
    throw std::runtime_error("RunFlowToy: sampling failed (" + result.sampling.message + ").");
  }
  result.target_samples = models::SampleToy(options.target, options.eval_samples, eval_rng);
  result.w2 = models::Wasserstein2(result.samples, result.target_samples);
  return result;
}

}  // namespace hpn::studies
