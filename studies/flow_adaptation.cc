#include "hpn/studies/flow_adaptation.h"

#include <numeric>
#include <string>

#include "hpn/internal/check.h"
#include "hpn/models/networks/trainer.h"
#include "hpn/rng.h"

namespace hpn::studies {

models::PhysicsFlowOptions FlowAdaptationOptions::ScratchDefaults() {
  models::PhysicsFlowOptions o;
  o.conditioning = models::FlowConditioning::kEntangled;
  o.hidden = {64, 64};
  o.training.iterations = 3000;
  return o;
}

void FlowAdaptationOptions::Validate() const {
  constexpr const char* kFunction = "FlowAdaptationOptions";
  if (regime == models::AdaptationRegime::kFinetune) {
    hpn::internal::ThrowInvalidArgument(kFunction, "the flow experiment compares freeze and scratch only.");
  }
  hpn::internal::CheckPositive(kFunction, "interface_iterations", interface_iterations);
  hpn::internal::CheckPositive(kFunction, "batch_size", batch_size);
  hpn::internal::CheckNonNegative(kFunction, "path_sigma", path_sigma);
  hpn::internal::CheckPositive(kFunction, "learning_rate", learning_rate);
  hpn::internal::CheckNonNegative(kFunction, "action_weight", interface.action_weight);
  hpn::internal::CheckPositive(kFunction, "max_heldout", max_heldout);
  scratch.training.Validate();
  density.ode.Validate();
}

nlohmann::json FlowAdaptationOptions::ToJson() const {
  return {{"regime", models::ToString(regime)},
          {"interface_hidden", interface.interface_hidden},
          {"action_weight", interface.action_weight},
          {"interface_iterations", interface_iterations},
          {"path_sigma", path_sigma},
          {"batch_size", batch_size},
          {"learning_rate", learning_rate},
          {"scratch", scratch.ToJson()},
          {"density", density.ToJson()},
          {"max_heldout", max_heldout}};
}

namespace {

// The log-density and the next state from the source's mean, for conditions c.
FlowAdaptationResult Evaluate(const models::FlowModel& flow, const TransitionTable& heldout, const Eigen::MatrixXd& c,
                              const models::FlowDensityOptions& density) {
  FlowAdaptationResult r;
  Eigen::VectorXd log_p;
  r.density_solve = models::FlowLogDensity(flow, heldout.next_states - heldout.states, c, density, &log_p);
  if (!r.density_solve.success) throw std::runtime_error("AdaptFlow: the density solve failed (" + r.density_solve.message + ").");
  r.heldout_log_density = log_p.mean();
  Eigen::MatrixXd change;
  const ode::OdeSummary s = models::SampleFlow(flow, Eigen::MatrixXd::Zero(flow.field.state_dim(), heldout.size()), c, density.ode, &change);
  if (!s.success) throw std::runtime_error("AdaptFlow: sampling failed (" + s.message + ").");
  r.next_state_mse = (heldout.states + change - heldout.next_states).colwise().squaredNorm().mean();
  return r;
}

TransitionTable FirstColumns(const TransitionTable& t, int64_t count) {
  std::vector<int64_t> columns(std::min(count, t.size()));
  std::iota(columns.begin(), columns.end(), 0);
  return t.Select(columns);
}

// Fits g by the CFM loss through the frozen field plus the action term.
models::RegressionNetwork FitInterfaceThroughFlow(const models::FlowModel& flow, const TransitionTable& shots,
                                                  const FlowAdaptationOptions& options) {
  std::mt19937_64 rng(DeriveSeed(options.seed, 21));
  models::RegressionNetwork g = models::MakeInterface(shots, options.interface, rng);
  const int dz = static_cast<int>(shots.states.rows()), da = static_cast<int>(shots.actions.rows());
  const int batch = options.batch_size;
  const Eigen::MatrixXd interface_inputs = models::InterfaceInputs(shots);
  const Eigen::MatrixXd targets = flow.state.Normalize(shots.next_states - shots.states);
  const Eigen::ArrayXd action_scale = flow.condition.scale.tail(da).array();
  const Eigen::ArrayXd g_scale = g.output_normalizer().scale.array();
  models::TrainOptions adam_options;  // Adam's betas and epsilon at their defaults, a constant rate
  adam_options.learning_rate = options.learning_rate;
  adam_options.final_learning_rate_fraction = 1.0;
  models::Adam adam(adam_options, {g.mlp().num_parameters()}, options.interface_iterations);
  models::RegressionNetwork::Workspace g_ws;
  models::MlpWorkspace<double> v_ws;
  Eigen::VectorXd g_gradient(g.mlp().num_parameters()), v_gradient(flow.field.network().num_parameters());
  Eigen::MatrixXd inputs, x1(dz, batch), g_in(interface_inputs.rows(), batch), a(da, batch), c(dz + da, batch),
      field_inputs, input_gradient;
  Eigen::RowVectorXd t(batch);
  for (int iteration = 0; iteration < options.interface_iterations; ++iteration) {
    const std::vector<int64_t> drawn = SampleWithReplacement(static_cast<uint64_t>(shots.size()), batch, rng);
    for (int i = 0; i < batch; ++i) {
      const int64_t k = drawn[i];
      x1.col(i) = targets.col(k);
      g_in.col(i) = interface_inputs.col(k);
      a.col(i) = shots.actions.col(k);
      t[i] = Uniform01(rng);
    }
    const Eigen::MatrixXd x0 = models::SampleSource(flow, batch, rng);
    const Eigen::MatrixXd eps = Eigen::MatrixXd::NullaryExpr(dz, batch, [&] { return StandardNormal(rng); });
    const Eigen::MatrixXd& a_hat = g.ForwardBatch(g_in, &g_ws);
    c << g_in.topRows(dz), a_hat;
    const Eigen::MatrixXd xt = x0 + (x1 - x0) * t.asDiagonal() + options.path_sigma * eps;
    flow.field.FillInputs(xt, t, flow.condition.Normalize(c), &field_inputs);
    flow.field.network().ForwardBatch(field_inputs, &v_ws);
    const Eigen::MatrixXd residual = v_ws.output() - (x1 - x0);
    // d CFM / d a_hat through the frozen field (its own gradient is discarded).
    v_gradient.setZero();
    flow.field.network().BackwardBatch(residual * (2.0 / static_cast<double>(residual.size())), &v_ws, &v_gradient,
                                       &input_gradient);
    Eigen::MatrixXd a_gradient = (input_gradient.bottomRows(da).array().colwise() / action_scale).matrix();
    // The action term, in g's output units, as Adapt's.
    a_gradient += (options.interface.action_weight * 2.0 / (static_cast<double>(batch) * da)) *
                  ((a_hat - a).array().colwise() / g_scale.square()).matrix();
    g_gradient.setZero();
    g.BackwardBatch(a_gradient, &g_ws, &g_gradient, nullptr);
    adam.Step({{&g_gradient, &g.mutable_mlp().mutable_parameters()}});
  }
  return g;
}

}  // namespace

FlowAdaptationResult ScoreWithTrueActions(const models::FlowModel& physics, const TransitionTable& heldout,
                                          const FlowAdaptationOptions& options) {
  const TransitionTable scored = FirstColumns(heldout, options.max_heldout);
  return Evaluate(physics, scored, models::FlowConditionsOf(scored, models::FlowConditioning::kPhysics),
                  options.density);
}

FlowAdaptationResult AdaptFlow(const models::FlowModel& physics, const TransitionTable& shots,
                               const TransitionTable& heldout, const FlowAdaptationOptions& options) {
  constexpr const char* kFunction = "AdaptFlow";
  options.Validate();
  if (shots.size() == 0 || heldout.size() == 0) {
    hpn::internal::ThrowInvalidArgument(kFunction, "the shots and the held-out set must not be empty.");
  }
  hpn::internal::CheckSizeMatch(kFunction, "the flow's condition_dim", physics.field.condition_dim(),
                                "dim z + dim a", shots.states.rows() + shots.actions.rows());
  const TransitionTable scored = FirstColumns(heldout, options.max_heldout);
  if (options.regime == models::AdaptationRegime::kFreeze) {
    const models::RegressionNetwork g = FitInterfaceThroughFlow(physics, shots, options);
    Eigen::MatrixXd c(scored.states.rows() + scored.actions.rows(), scored.size());
    c << scored.states, g.PredictBatch(models::InterfaceInputs(scored));
    return Evaluate(physics, scored, c, options.density);
  }
  models::PhysicsFlowOptions scratch = options.scratch;
  scratch.training.seed = options.seed;
  const models::FlowModel flow = models::FitPhysicsFlow(shots, scratch);
  return Evaluate(flow, scored, models::FlowConditionsOf(scored, models::FlowConditioning::kEntangled), options.density);
}

}  // namespace hpn::studies
