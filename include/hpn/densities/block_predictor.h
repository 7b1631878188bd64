// hpn/densities/block_predictor.h: a model's mean prediction evaluated on column blocks, the
// shape the batched scorer and the batched inverse dynamics consume.
//
// A predictor maps two column blocks with one sample per column -- (states, actions) ->
// next states for a dynamics, (states, commands) -> actions for one operator's habit --
// in Scalar (float or double), reusing its buffers across calls. It is not thread-safe:
// each thread takes its own Clone(). hpn's networks give a folded network with an analytic
// Jacobian (models/networks/folded_predictor.h); any other model can be wrapped from a
// batched function in double.
//
//   std::unique_ptr<BlockPredictor<float>> f32 = dynamics.MakeBlockPredictor<float>();
//   const Eigen::MatrixXf& next = f32->Predict(states, actions);
#ifndef HPN_DENSITIES_BLOCK_PREDICTOR_H_
#define HPN_DENSITIES_BLOCK_PREDICTOR_H_

#include <functional>
#include <memory>

#include <Eigen/Core>

namespace hpn::densities {

template <typename Scalar>
class BlockPredictor {
 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  virtual ~BlockPredictor() = default;
  virtual std::unique_ptr<BlockPredictor> Clone() const = 0;

  // The prediction for `first` and `second` (same number of columns); the reference
  // stays valid until the next call.
  virtual const Matrix& Predict(const Eigen::Ref<const Matrix>& first, const Eigen::Ref<const Matrix>& second) = 0;

  // Whether PredictWithJacobian gives the Jacobian.
  virtual bool has_jacobian() const { return false; }
  // The prediction and its Jacobian with respect to the inputs [first; second] (or, with
  // second_only, to `second` alone): output_dim x (count N) for count inputs, block j
  // (columns j N .. j N + N - 1) holding d prediction / d input j of every sample.
  // Returns false, leaving both untouched, for a model that offers no Jacobian (the
  // caller then differentiates another way).
  virtual bool PredictWithJacobian(const Eigen::Ref<const Matrix>& first, const Eigen::Ref<const Matrix>& second,
                                   Matrix* prediction, Matrix* jacobian, bool second_only = false) {
    (void)first, (void)second, (void)prediction, (void)jacobian, (void)second_only;
    return false;
  }
};

// A batched function in double (e.g. a user model's PredictBatch), cast to Scalar and back.
using BatchFunction = std::function<Eigen::MatrixXd(const Eigen::MatrixXd& first, const Eigen::MatrixXd& second)>;
template <typename Scalar>
std::unique_ptr<BlockPredictor<Scalar>> MakeFunctionPredictor(BatchFunction function);

}  // namespace hpn::densities

#endif  // HPN_DENSITIES_BLOCK_PREDICTOR_H_
