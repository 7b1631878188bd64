#include "hpn/models/flows/flow_matching.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>
#include <span>
#include <string>

#include <tbb/task_group.h>

#include "hpn/internal/check.h"
#include "hpn/models/networks/trainer.h"
#include "hpn/rng.h"

namespace hpn::models {

void FlowMatchingOptions::Validate() const {
  constexpr const char* kFunction = "FlowMatchingOptions";
  hpn::internal::CheckNonNegative(kFunction, "sigma", sigma);
  hpn::internal::CheckPositive(kFunction, "iterations", iterations);
  hpn::internal::CheckPositive(kFunction, "batch_size", batch_size);
  hpn::internal::CheckPositive(kFunction, "learning_rate", learning_rate);
  hpn::internal::CheckNonNegative(kFunction, "checkpoint_every", checkpoint_every);
  hpn::internal::CheckPositive(kFunction, "progress_every", progress_every);
  sinkhorn.Validate();
}

nlohmann::json FlowMatchingOptions::ToJson() const {
  nlohmann::json j = {{"method", ToString(method)},   {"sigma", sigma},
                      {"pairing", ToString(pairing)}, {"iterations", iterations},
                      {"batch_size", batch_size},     {"learning_rate", learning_rate},
                      {"optimizer", "adam"},          {"seed", seed},
                      {"ranks", ranks != nullptr ? ranks->size() : 1}};
  if (pairing == OtPairing::kSinkhorn) {
    j["sinkhorn"] = {{"epsilon", sinkhorn.epsilon},
                     {"max_iterations", sinkhorn.max_iterations},
                     {"tolerance", sinkhorn.tolerance}};
  }
  return j;
}

Eigen::MatrixXd ConditionalFlowMatcher::Mean(const Eigen::MatrixXd& x0, const Eigen::MatrixXd& x1,
                                             const Eigen::RowVectorXd& t) const {
  return x0 + (x1 - x0) * t.asDiagonal();
}

Eigen::MatrixXd ConditionalFlowMatcher::SampleXt(const Eigen::MatrixXd& x0, const Eigen::MatrixXd& x1,
                                                 const Eigen::RowVectorXd& t, const Eigen::MatrixXd& eps) const {
  return Mean(x0, x1, t) + Sigma() * eps;
}

Eigen::MatrixXd ConditionalFlowMatcher::ConditionalVelocity(const Eigen::MatrixXd& x0, const Eigen::MatrixXd& x1) const {
  return x1 - x0;
}

void ConditionalFlowMatcher::Pair(Eigen::MatrixXd*, Eigen::MatrixXd*, Eigen::MatrixXd*, std::mt19937_64&) const {}

void ConditionalFlowMatcher::SamplePath(const Eigen::MatrixXd& x0, const Eigen::MatrixXd& x1, std::mt19937_64& rng,
                                        FlowMatchingBatch* b) const {
  b->t.resize(x0.cols());
  for (Eigen::Index i = 0; i < x0.cols(); ++i) b->t[i] = Uniform01(rng);
  b->eps = Eigen::MatrixXd::NullaryExpr(x0.rows(), x0.cols(), [&] { return StandardNormal(rng); });
  b->xt = SampleXt(x0, x1, b->t, b->eps);
  b->ut = ConditionalVelocity(x0, x1);
}

void OtConditionalFlowMatcher::Pair(Eigen::MatrixXd* x0, Eigen::MatrixXd* x1, Eigen::MatrixXd* c,
                                    std::mt19937_64& rng) const {
  const OtPlan plan = pairing_ == OtPairing::kExact ? ExactOtPlan(*x0, *x1) : SinkhornPlan(*x0, *x1, sinkhorn_);
  const auto pairs = SamplePairs(plan, static_cast<int>(x0->cols()), rng);
  Eigen::MatrixXd a(x0->rows(), pairs.size()), b(x1->rows(), pairs.size()), cc(c->rows(), pairs.size());
  for (size_t k = 0; k < pairs.size(); ++k) {
    a.col(k) = x0->col(pairs[k].first);
    b.col(k) = x1->col(pairs[k].second);
    if (c->rows() > 0) cc.col(k) = c->col(pairs[k].second);
  }
  *x0 = std::move(a);
  *x1 = std::move(b);
  *c = std::move(cc);
}

double FlowMatchingLoss(const VelocityField& field, const Eigen::MatrixXd& x0, const Eigen::MatrixXd& x1,
                        const Eigen::MatrixXd& c, const Eigen::RowVectorXd& t, const Eigen::MatrixXd& eps,
                        double sigma) {
  constexpr const char* kFunction = "FlowMatchingLoss";
  hpn::internal::CheckSizeMatch(kFunction, "x1.cols()", x1.cols(), "x0.cols()", x0.cols());
  hpn::internal::CheckSizeMatch(kFunction, "eps.cols()", eps.cols(), "x0.cols()", x0.cols());
  const ConditionalFlowMatcher path(sigma);
  Eigen::MatrixXd inputs;
  field.FillInputs(path.SampleXt(x0, x1, t, eps), t, c, &inputs);
  MlpWorkspace<double> ws;
  field.network().ForwardBatch(inputs, &ws);
  const Eigen::MatrixXd target = path.ConditionalVelocity(x0, x1);
  return (ws.output() - target).squaredNorm() / static_cast<double>(target.size());
}

namespace {

// One iteration's training pairs: drawn and paired (the OT plan, for OT-CFM).
struct PairedBatch {
  Eigen::MatrixXd x0, x1, c;
  double plan_seconds = 0.0;
};

// Rank 0's `planned` pairs into every other rank's `received` (`message` is reused).
void BroadcastPairs(const JobRanks& ranks, const PairedBatch* planned, PairedBatch* received, std::string* message) {
  const auto put = [message](const Eigen::MatrixXd& m) {
    const Eigen::Index shape[2] = {m.rows(), m.cols()};
    message->append(reinterpret_cast<const char*>(shape), sizeof shape);
    message->append(reinterpret_cast<const char*>(m.data()), sizeof(double) * m.size());
  };
  message->clear();
  if (ranks.rank() == 0) {
    put(planned->x0);
    put(planned->x1);
    put(planned->c);
    message->append(reinterpret_cast<const char*>(&planned->plan_seconds), sizeof(double));
  }
  ranks.Broadcast(message);
  if (ranks.rank() == 0) return;
  const char* at = message->data();
  const auto take = [&at](Eigen::MatrixXd* m) {
    Eigen::Index shape[2];
    std::memcpy(shape, at, sizeof shape);
    at += sizeof shape;
    m->resize(shape[0], shape[1]);
    std::memcpy(m->data(), at, sizeof(double) * m->size());
    at += sizeof(double) * m->size();
  };
  take(&received->x0);
  take(&received->x1);
  take(&received->c);
  std::memcpy(&received->plan_seconds, at, sizeof(double));
}

}  // namespace

FlowMatchingSummary TrainFlowMatching(VelocityField* field, FlowMatchingData& data,
                                      const FlowMatchingOptions& options) {
  constexpr const char* kFunction = "TrainFlowMatching";
  options.Validate();
  const auto start = std::chrono::steady_clock::now();
  std::mt19937_64 rng(options.seed);  // the path's draws (t, eps)
  const int d = field->state_dim(), batch = options.batch_size;
  Mlp<double>& network = field->mutable_network();
  TrainOptions adam_options;  // Adam's betas and epsilon at their defaults, a constant rate, no decay
  adam_options.learning_rate = options.learning_rate;
  adam_options.final_learning_rate_fraction = 1.0;
  Adam adam(adam_options, {network.num_parameters()}, options.iterations);
  Eigen::VectorXd gradient(network.num_parameters());
  Eigen::MatrixXd inputs, residual;
  std::unique_ptr<ConditionalFlowMatcher> matcher =
      options.method == FlowMatchingMethod::kOtcfm
          ? std::make_unique<OtConditionalFlowMatcher>(options.sigma, options.pairing, options.sinkhorn)
          : std::make_unique<ConditionalFlowMatcher>(options.sigma);
  // Iteration i's pairs come from their own stream, DeriveSeed(seed, i): so later
  // iterations' pairs (with their exact plans, most of an OT-CFM step) are drawn on other
  // threads while this one trains, and the model is the same on any number of threads.
  const auto pair = [&](int iteration, PairedBatch* p) {
    std::mt19937_64 draw(DeriveSeed(options.seed, 0x70616972ull + static_cast<uint64_t>(iteration)));
    data.Draw(batch, draw, &p->x0, &p->x1, &p->c);
    if (p->x0.rows() != d || p->x1.rows() != d || p->x0.cols() != batch || p->x1.cols() != batch ||
        p->c.rows() != field->condition_dim() || (p->c.rows() > 0 && p->c.cols() != batch)) {
      hpn::internal::ThrowInvalidArgument(kFunction, "the data's draw does not match the field's dimensions.");
    }
    const auto plan_start = std::chrono::steady_clock::now();
    matcher->Pair(&p->x0, &p->x1, &p->c, draw);
    p->plan_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - plan_start).count();
  };
  MlpWorkspace<double> ws;
  FlowMatchingBatch b;
  FlowMatchingSummary summary;
  double window_loss = 0.0;
  int window_count = 0;
  // kAhead iterations' pairs are planned at once, by whichever threads are free (the one
  // that trains helps while it waits): on 2 cores both are busy, as OT-CFM's plans are
  // several times its gradient steps.
  constexpr int kAhead = 3;
  std::array<PairedBatch, kAhead> slots;
  std::array<tbb::task_group, kAhead> planning;
  const auto plan_ahead = [&](int iteration) {
    if (iteration <= options.iterations) {
      planning[iteration % kAhead].run([&, iteration] { pair(iteration, &slots[iteration % kAhead]); });
    }
  };
  const auto wait_all = [&] {
    for (tbb::task_group& g : planning) {
      try {
        g.wait();  // never leave a planning task running past its data
      } catch (...) {
      }
    }
  };
  // Over MPI ranks, rank 0 alone draws and plans; every rank receives its pairs, samples
  // the same path over the whole batch and steps on its share of the columns.
  const JobRanks& ranks = options.ranks != nullptr ? *options.ranks : SingleProcessRanks();
  const bool plans = ranks.rank() == 0;
  const RankShare share = ShareOf(batch, ranks.rank(), ranks.size());
  const double values = static_cast<double>(d) * batch;  // the loss is a mean over the batch's values
  PairedBatch received;
  std::string message;
  std::vector<double> reduced;
  const std::vector<std::span<double>> parts = {std::span<double>(gradient.data(), gradient.size())};
  if (plans) {
    for (int iteration = 1; iteration <= kAhead; ++iteration) plan_ahead(iteration);
  }
  for (int iteration = 1; iteration <= options.iterations; ++iteration) {
    double loss = 0.0;
    try {
      // Rethrows the planning task's error, if any; an enclosing parallel loop that was
      // cancelled (another task failed) cancels the plan too, and this run with it.
      if (plans && planning[iteration % kAhead].wait() == tbb::task_group_status::canceled) {
        hpn::internal::ThrowInvalidArgument(kFunction, "cancelled: a task running beside it failed.");
      }
      if (ranks.size() > 1) BroadcastPairs(ranks, &slots[iteration % kAhead], &received, &message);
      const PairedBatch& current = plans ? slots[iteration % kAhead] : received;
      summary.plan_seconds += current.plan_seconds;
      matcher->SamplePath(current.x0, current.x1, rng, &b);
      const bool conditioned = current.c.cols() > 0;  // an unconditional flow's c is empty
      field->FillInputs(b.xt.middleCols(share.first, share.count), b.t.segment(share.first, share.count),
                        current.c.middleCols(conditioned ? share.first : 0, conditioned ? share.count : 0), &inputs);
      gradient.setZero();
      if (share.count > 0) {
        network.ForwardBatch(inputs, &ws);
        residual = ws.output() - b.ut.middleCols(share.first, share.count);
        loss = residual.squaredNorm() / values;
        network.BackwardBatch(residual * (2.0 / values), &ws, &gradient);
      }
      if (ranks.size() > 1) {
        loss = SumPartsAndLoss(ranks, parts, loss, &reduced);
      }
      if (!std::isfinite(loss)) {
        hpn::internal::ThrowDomainError(kFunction, "the loss became " + hpn::internal::FormatValue(loss) +
                                                       " at iteration " + std::to_string(iteration) +
                                                       "; lower the learning rate.");
      }
      adam.Step({{&gradient, &network.mutable_parameters()}});
    } catch (...) {
      wait_all();
      throw;
    }
    if (plans) plan_ahead(iteration + kAhead);  // into the slot just used
    window_loss += loss;
    ++window_count;
    if (iteration % options.progress_every == 0 || iteration == options.iterations) {
      summary.final_loss = window_loss / window_count;
      summary.loss_curve.push_back(summary.final_loss);
      if (options.progress) options.progress(iteration, options.iterations, summary.final_loss);
      window_loss = 0.0;
      window_count = 0;
    }
    if (options.checkpoint && options.checkpoint_every > 0 && iteration % options.checkpoint_every == 0) {
      options.checkpoint(iteration);
    }
  }
  summary.iterations = options.iterations;
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary.iterations_per_second = summary.iterations / summary.seconds;
  return summary;
}

}  // namespace hpn::models
