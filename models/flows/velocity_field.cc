#include "hpn/models/flows/velocity_field.h"

#include <string>

#include "hpn/internal/check.h"

namespace hpn::models {

MlpSpec VelocityFieldSpec::ToMlpSpec() const {
  MlpSpec spec{{state_dim + 1 + condition_dim}, activation};
  spec.widths.insert(spec.widths.end(), hidden.begin(), hidden.end());
  spec.widths.push_back(state_dim);
  return spec;
}

void VelocityFieldSpec::Validate() const {
  hpn::internal::CheckPositive("VelocityFieldSpec", "state_dim", state_dim);
  hpn::internal::CheckNonNegative("VelocityFieldSpec", "condition_dim", condition_dim);
  ToMlpSpec().Validate();
}

nlohmann::json VelocityFieldSpec::ToJson() const {
  return {{"state_dim", state_dim}, {"condition_dim", condition_dim}, {"hidden", hidden},
          {"activation", ToString(activation)}};
}

VelocityField::VelocityField(const VelocityFieldSpec& spec, std::mt19937_64& rng)
    : spec_(spec), network_((spec.Validate(), spec.ToMlpSpec()), rng) {}

VelocityField::VelocityField(const VelocityFieldSpec& spec, Mlp<double> network)
    : spec_(spec), network_(std::move(network)) {
  spec_.Validate();
  if (network_.spec().widths != spec_.ToMlpSpec().widths) {
    hpn::internal::ThrowInvalidArgument("VelocityField", "the network's widths do not match the spec.");
  }
}

void VelocityField::CheckBatch(const char* function, const Eigen::Ref<const Eigen::MatrixXd>& x,
                               const Eigen::Ref<const Eigen::MatrixXd>& c) const {
  hpn::internal::CheckSizeMatch(function, "x.rows()", x.rows(), "state_dim", spec_.state_dim);
  hpn::internal::CheckSizeMatch(function, "c.rows()", c.rows(), "condition_dim", spec_.condition_dim);
  if (spec_.condition_dim > 0) hpn::internal::CheckSizeMatch(function, "c.cols()", c.cols(), "x.cols()", x.cols());
}

void VelocityField::FillInputs(const Eigen::Ref<const Eigen::MatrixXd>& x,
                               const Eigen::Ref<const Eigen::RowVectorXd>& t,
                               const Eigen::Ref<const Eigen::MatrixXd>& c, Eigen::MatrixXd* inputs) const {
  CheckBatch("VelocityField::FillInputs", x, c);
  hpn::internal::CheckSizeMatch("VelocityField::FillInputs", "t.size()", t.size(), "x.cols()", x.cols());
  const int d = spec_.state_dim;
  inputs->resize(network_.input_dim(), x.cols());
  inputs->topRows(d) = x;
  inputs->row(d) = t;
  if (spec_.condition_dim > 0) inputs->bottomRows(spec_.condition_dim) = c;
}

void VelocityField::EvaluateBatch(double t, const Eigen::Ref<const Eigen::MatrixXd>& x,
                                  const Eigen::Ref<const Eigen::MatrixXd>& c, Eigen::Ref<Eigen::MatrixXd> v,
                                  Workspace* ws) const {
  FillInputs(x, Eigen::RowVectorXd::Constant(x.cols(), t), c, &ws->inputs);
  network_.ForwardBatch(ws->inputs, &ws->mlp);
  v = ws->mlp.output();
}

void VelocityField::EvaluateBatchWithTrace(double t, const Eigen::Ref<const Eigen::MatrixXd>& x,
                                           const Eigen::Ref<const Eigen::MatrixXd>& c,
                                           Eigen::Ref<Eigen::MatrixXd> v, Eigen::Ref<Eigen::VectorXd> trace,
                                           Workspace* ws, const Eigen::MatrixXd* probes) const {
  constexpr const char* kFunction = "VelocityField::EvaluateBatchWithTrace";
  EvaluateBatch(t, x, c, v, ws);
  const int d = spec_.state_dim;
  const int64_t n = x.cols();
  ws->tangents.setZero(network_.input_dim(), n);  // reallocates only when the batch changes
  if (probes != nullptr) {
    hpn::internal::CheckSizeMatch(kFunction, "probes->rows()", probes->rows(), "state_dim", d);
    hpn::internal::CheckSizeMatch(kFunction, "probes->cols()", probes->cols(), "x.cols()", n);
    ws->tangents.topRows(d) = *probes;
    network_.TangentBatch(ws->tangents, &ws->mlp, &ws->output_tangents);
    trace = probes->cwiseProduct(ws->output_tangents).colwise().sum().transpose();
    return;
  }
  // Exact: sum over k of (dv/dx e_k)_k, one tangent pass per state dimension.
  trace.setZero();
  for (int k = 0; k < d; ++k) {
    if (k > 0) ws->tangents.row(k - 1).setZero();
    ws->tangents.row(k).setOnes();
    network_.TangentBatch(ws->tangents, &ws->mlp, &ws->output_tangents);
    trace += ws->output_tangents.row(k).transpose();
  }
}

}  // namespace hpn::models
