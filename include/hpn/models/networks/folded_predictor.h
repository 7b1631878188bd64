// hpn/models/networks/folded_predictor.h: a RegressionNetwork as a densities::BlockPredictor
// (densities/block_predictor.h), folded into float or double (folded_network.h), with the
// network's analytic Jacobian.
//
//   std::unique_ptr<densities::BlockPredictor<float>> f32 = MakeFoldedPredictor<float>(network);
#ifndef HPN_MODELS_FOLDED_PREDICTOR_H_
#define HPN_MODELS_FOLDED_PREDICTOR_H_

#include <memory>

#include <Eigen/Core>

#include "hpn/densities/block_predictor.h"
#include "hpn/models/networks/regression_network.h"

namespace hpn::models {

// The network on [first; second; constant_inputs] (constant_inputs, e.g. a pooled habit
// model's operator code, are the same for every sample), folded into Scalar.
template <typename Scalar>
std::unique_ptr<densities::BlockPredictor<Scalar>> MakeFoldedPredictor(const RegressionNetwork& network,
                                                                       Eigen::VectorXd constant_inputs = {});

}  // namespace hpn::models

#endif  // HPN_MODELS_FOLDED_PREDICTOR_H_
