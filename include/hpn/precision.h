// hpn/precision.h: the arithmetic a batched network evaluation or a fit runs in.
//
// float32 is about twice float64's GEMM rate (and Eigen's float tanh is vectorised);
// float64 is kept for checks and for objectives without a float path. The trainer
// (TrainOptions::precision) and the scorer (ReverseScoringOptions::precision) both take it.
#ifndef HPN_PRECISION_H_
#define HPN_PRECISION_H_

#include "hpn/internal/enum_names.h"

namespace hpn {

enum class Precision { kFloat32, kFloat64 };

HPN_ENUM_NAMES(Precision, ParsePrecision, "precision", {Precision::kFloat32, "float32"}, {Precision::kFloat64, "float64"})

}  // namespace hpn

#endif  // HPN_PRECISION_H_
