#include "hpn/models/flows/physics_flow.h"

#include <numeric>
#include <string>

#include "hpn/internal/check.h"
#include "hpn/rng.h"

namespace hpn::models {

FlowMatchingOptions PhysicsFlowOptions::DefaultTraining() {
  FlowMatchingOptions t;
  t.method = FlowMatchingMethod::kIcfm;
  t.sigma = 0.01;
  t.iterations = 6000;
  return t;
}

nlohmann::json PhysicsFlowOptions::ToJson() const {
  return {{"conditioning", ToString(conditioning)},
          {"hidden", hidden},
          {"activation", ToString(activation)},
          {"training", training.ToJson()}};
}

Eigen::MatrixXd FlowConditionsOf(const TransitionTable& table, FlowConditioning conditioning) {
  const Eigen::MatrixXd& second = conditioning == FlowConditioning::kPhysics ? table.actions : table.commands;
  Eigen::MatrixXd c(table.states.rows() + second.rows(), table.size());
  c << table.states, second;
  return c;
}

SampleFlowData::SampleFlowData(const FlowModel& flow, const Eigen::MatrixXd& targets, const Eigen::MatrixXd& conditions)
    : flow_(flow), targets_(flow.state.Normalize(targets)), conditions_(flow.condition.Normalize(conditions)) {
  hpn::internal::CheckSizeMatch("SampleFlowData", "conditions.cols()", conditions.cols(), "targets.cols()",
                                targets.cols());
  if (targets.cols() == 0) hpn::internal::ThrowInvalidArgument("SampleFlowData", "there are no samples.");
}

SampleFlowData::SampleFlowData(const TransitionTable& table, const FlowModel& flow, FlowConditioning conditioning)
    : SampleFlowData(flow, table.next_states - table.states, FlowConditionsOf(table, conditioning)) {}

void SampleFlowData::Draw(int count, std::mt19937_64& rng, Eigen::MatrixXd* x0, Eigen::MatrixXd* x1,
                              Eigen::MatrixXd* c) {
  *x0 = SampleSource(flow_, count, rng);
  x1->resize(targets_.rows(), count);
  c->resize(conditions_.rows(), count);
  const std::vector<int64_t> drawn = SampleWithReplacement(static_cast<uint64_t>(targets_.cols()), count, rng);
  for (int i = 0; i < count; ++i) {
    x1->col(i) = targets_.col(drawn[i]);
    c->col(i) = conditions_.col(drawn[i]);
  }
}

FlowModel MakePhysicsFlow(const TransitionTable& train, const PhysicsFlowOptions& options) {
  if (train.size() < 2) hpn::internal::ThrowInvalidArgument("MakePhysicsFlow", "needs at least 2 transitions.");
  const Eigen::MatrixXd conditions = FlowConditionsOf(train, options.conditioning);
  const VelocityFieldSpec spec{static_cast<int>(train.states.rows()), static_cast<int>(conditions.rows()),
                               options.hidden, options.activation};
  std::mt19937_64 init_rng(DeriveSeed(options.training.seed, 1));
  FlowModel flow = MakeFlowModel(spec, ToyDistribution::kStandardNormal, init_rng);
  flow.state = Normalizer::Fit(train.next_states - train.states);
  flow.condition = Normalizer::Fit(conditions);
  return flow;
}

FlowModel FitPhysicsFlow(const TransitionTable& train, const PhysicsFlowOptions& options) {
  FlowModel flow = MakePhysicsFlow(train, options);
  SampleFlowData data(train, flow, options.conditioning);
  TrainFlowMatching(&flow.field, data, options.training);
  return flow;
}

nlohmann::json CfmShuffle::ToJson() const {
  return {{"loss_true", loss_true}, {"loss_shuffled", loss_shuffled}, {"ratio", ratio}};
}

CfmShuffle CfmShuffleRatio(const FlowModel& flow, const TransitionTable& data, double sigma, uint64_t seed) {
  constexpr const char* kFunction = "CfmShuffleRatio";
  if (data.size() < 2) hpn::internal::ThrowInvalidArgument(kFunction, "the evaluation set needs 2 transitions.");
  hpn::internal::CheckSizeMatch(kFunction, "the flow's condition_dim", flow.field.condition_dim(),
                                "dim z + dim a", data.states.rows() + data.actions.rows());
  std::mt19937_64 rng(seed);
  const int64_t n = data.size();
  const Eigen::MatrixXd x1 = flow.state.Normalize(data.next_states - data.states);
  const Eigen::MatrixXd x0 = SampleSource(flow, static_cast<int>(n), rng);
  Eigen::RowVectorXd t(n);
  for (int64_t i = 0; i < n; ++i) t[i] = Uniform01(rng);
  const Eigen::MatrixXd eps = Eigen::MatrixXd::NullaryExpr(x1.rows(), n, [&] { return StandardNormal(rng); });
  std::vector<int64_t> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  Shuffle(perm, rng);
  // [z; a] normalised once; the shuffled conditions permute only the action rows.
  const Eigen::MatrixXd c = flow.condition.Normalize(FlowConditionsOf(data, FlowConditioning::kPhysics));
  const int64_t da = data.actions.rows();
  Eigen::MatrixXd c_shuffled = c;
  for (int64_t i = 0; i < n; ++i) c_shuffled.col(i).tail(da) = c.col(perm[i]).tail(da);
  CfmShuffle out;
  out.loss_true = FlowMatchingLoss(flow.field, x0, x1, c, t, eps, sigma);
  out.loss_shuffled = FlowMatchingLoss(flow.field, x0, x1, c_shuffled, t, eps, sigma);
  out.ratio = out.loss_shuffled / out.loss_true;
  return out;
}

}  // namespace hpn::models
