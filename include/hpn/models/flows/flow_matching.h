// hpn/models/flows/flow_matching.h: conditional flow matching, I-CFM and OT-CFM (docs/method.md §5).
//
// Each iteration draws a minibatch x0 (source), x1 (target) with conditions c, pairs them
// (icfm: as drawn; otcfm: `batch` pairs drawn i.i.d. from the exact minibatch OT plan,
// squared Euclidean cost, as the public OT-CFM reference does; Sinkhorn's plan as an
// option), draws t ~ U[0, 1] and eps ~ N(0, I), and takes one Adam step on
//
//   L = mean |v(x_t, t | c) - (x1 - x0)|^2,   x_t = (1 - t) x0 + t x1 + sigma eps
//
// (the mean over samples and coordinates, as the reference's MSE). A condition stays
// with its x1 when pairs are re-drawn. With conditions, OT pairing makes x0 depend on c,
// so a conditional flow should use icfm unless that bias is wanted.
//
//   FlowMatchingSummary s = TrainFlowMatching(&field, data, options);
#ifndef HPN_MODELS_FLOW_MATCHING_H_
#define HPN_MODELS_FLOW_MATCHING_H_

#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "hpn/internal/enum_names.h"
#include "hpn/internal/json_fields.h"
#include "hpn/job_ranks.h"
#include "hpn/models/flows/optimal_transport.h"
#include "hpn/models/flows/velocity_field.h"

namespace hpn::models {

enum class FlowMatchingMethod { kIcfm, kOtcfm };
HPN_ENUM_NAMES(FlowMatchingMethod, ParseFlowMatchingMethod, "method", {FlowMatchingMethod::kIcfm, "icfm"}, {FlowMatchingMethod::kOtcfm, "otcfm"})

enum class OtPairing { kExact, kSinkhorn };
HPN_ENUM_NAMES(OtPairing, ParseOtPairing, "pairing", {OtPairing::kExact, "exact"}, {OtPairing::kSinkhorn, "sinkhorn"})

struct FlowMatchingOptions {
  FlowMatchingMethod method = FlowMatchingMethod::kOtcfm;
  double sigma = 0.1;                 // width of the probability path
  OtPairing pairing = OtPairing::kExact;
  SinkhornOptions sinkhorn;           // when pairing is kSinkhorn
  int iterations = 20000;
  int batch_size = 256;
  double learning_rate = 1e-3;        // constant, as the reference
  uint64_t seed = 0;
  // Called every checkpoint_every iterations (0: never) with the iteration reached, to
  // save the field (e.g. SaveFlowModel, which writes atomically).
  int checkpoint_every = 0;
  std::function<void(int)> checkpoint;
  // Called every progress_every iterations with (iteration, iterations, mean loss since last call).
  int progress_every = 200;
  std::function<void(int, int, double)> progress;
  // Data-parallel over MPI ranks (hpn-mpi's flow train sets it): rank 0 draws and plans
  // each minibatch and broadcasts its pairs, so the pairing does not depend on the number
  // of ranks; each rank steps on its share of the columns and the gradients are summed
  // by an allreduce. Null: this process alone. Rank 0's checkpoints are the ones written.
  const JobRanks* ranks = nullptr;

  void Validate() const;
  nlohmann::json ToJson() const;
};

struct FlowMatchingSummary {
  int iterations = 0;
  double final_loss = 0.0;            // mean over the last progress window
  double seconds = 0.0;
  double plan_seconds = 0.0;          // in the OT plans (on another thread, overlapping the steps, given two)
  double iterations_per_second = 0.0;
  std::vector<double> loss_curve;     // mean loss per progress window

  HPN_JSON_FIELDS(FlowMatchingSummary, iterations, final_loss, seconds, plan_seconds, iterations_per_second, loss_curve)
  nlohmann::json ToJson() const { return hpn::internal::FieldsToJson(*this); }
};

// One minibatch of the conditional path, one sample per column: t ~ U[0, 1],
// eps ~ N(0, I), the path point x_t and its regression target u_t.
struct FlowMatchingBatch {
  Eigen::RowVectorXd t;
  Eigen::MatrixXd xt, ut, eps;
};

// I-CFM's probability path in named pieces (as torchcfm's ConditionalFlowMatcher):
//
//   mu_t    = (1 - t) x0 + t x1                     Mean
//   sigma_t = sigma                                 Sigma
//   x_t     = mu_t + sigma_t eps                    SampleXt
//   u_t     = x1 - x0                               ConditionalVelocity
//
// A training step pairs the endpoints in place (Pair: as drawn, here), then draws t and
// eps (SamplePath), in that order from rng. A variant overrides only Pair.
class ConditionalFlowMatcher {
 public:
  explicit ConditionalFlowMatcher(double sigma) : sigma_(sigma) {}
  virtual ~ConditionalFlowMatcher() = default;

  double Sigma() const { return sigma_; }
  Eigen::MatrixXd Mean(const Eigen::MatrixXd& x0, const Eigen::MatrixXd& x1, const Eigen::RowVectorXd& t) const;
  Eigen::MatrixXd SampleXt(const Eigen::MatrixXd& x0, const Eigen::MatrixXd& x1, const Eigen::RowVectorXd& t,
                           const Eigen::MatrixXd& eps) const;
  Eigen::MatrixXd ConditionalVelocity(const Eigen::MatrixXd& x0, const Eigen::MatrixXd& x1) const;

  // Re-pairs x0 with x1 (conditions follow x1); I-CFM keeps the pairs as drawn.
  virtual void Pair(Eigen::MatrixXd* x0, Eigen::MatrixXd* x1, Eigen::MatrixXd* c, std::mt19937_64& rng) const;

  // Draws t and eps for the pairs (x0, x1) into *batch, reusing its buffers.
  void SamplePath(const Eigen::MatrixXd& x0, const Eigen::MatrixXd& x1, std::mt19937_64& rng,
                  FlowMatchingBatch* batch) const;

 private:
  double sigma_;
};

// OT-CFM: I-CFM on a minibatch re-paired by `batch` i.i.d. draws from the exact OT plan
// (squared Euclidean cost), or Sinkhorn's plan.
class OtConditionalFlowMatcher : public ConditionalFlowMatcher {
 public:
  OtConditionalFlowMatcher(double sigma, OtPairing pairing, SinkhornOptions sinkhorn)
      : ConditionalFlowMatcher(sigma), pairing_(pairing), sinkhorn_(sinkhorn) {}
  void Pair(Eigen::MatrixXd* x0, Eigen::MatrixXd* x1, Eigen::MatrixXd* c, std::mt19937_64& rng) const override;

 private:
  OtPairing pairing_;
  SinkhornOptions sinkhorn_;
};

// Where training pairs come from: `count` source points x0 (d x count) and target points
// x1 (d x count) with their conditions c (condition_dim x count; 0 rows if none).
// TrainFlowMatching draws several iterations' pairs at once on different threads, each
// with its own rng: Draw must not change the object (or must lock what it changes).
class FlowMatchingData {
 public:
  virtual ~FlowMatchingData() = default;
  virtual void Draw(int count, std::mt19937_64& rng, Eigen::MatrixXd* x0, Eigen::MatrixXd* x1,
                    Eigen::MatrixXd* c) = 0;
};

// Trains `field` in place. Throws std::invalid_argument for bad options or data whose
// shape disagrees with the field, std::domain_error if the loss stops being finite.
FlowMatchingSummary TrainFlowMatching(VelocityField* field, FlowMatchingData& data,
                                      const FlowMatchingOptions& options);

// The CFM loss of `field` on given draws (one column each), without training: x0, x1
// (d x N), c, t (N) and eps (d x N). For comparisons on the same draws (e.g. true vs
// shuffled actions).
double FlowMatchingLoss(const VelocityField& field, const Eigen::MatrixXd& x0, const Eigen::MatrixXd& x1,
                        const Eigen::MatrixXd& c, const Eigen::RowVectorXd& t, const Eigen::MatrixXd& eps,
                        double sigma);

}  // namespace hpn::models

#endif  // HPN_MODELS_FLOW_MATCHING_H_
