#include "hpn/inference/reverse_scorer.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <limits>
#include <mutex>
#include <numeric>
#include <optional>
#include <string>

#include "hpn/inference/posterior.h"
#include "hpn/models/folded_network.h"
#include "hpn/internal/check.h"
#include "hpn/rng.h"

namespace hpn::inference {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

nlohmann::json NumberOrNull(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

void CheckScores(const char* what, const Eigen::MatrixXd& values) {
  if (!values.allFinite()) {
    hpn::internal::ThrowDomainError("ScoreCandidateSets",
                                    std::string("the ") + what +
                                        " model returned NaN or Inf for a candidate; check the "
                                        "model file and the candidates' range.");
  }
}

}  // namespace

void ReverseScoringOptions::Validate() const {
  candidates.Validate();
  hpn::internal::CheckPositive("ReverseScoringOptions", "num_trials", num_trials);
  hpn::internal::CheckNonNegative("ReverseScoringOptions", "lambda", lambda);
  hpn::internal::CheckPositive("ReverseScoringOptions", "chunk_size", chunk_size);
}

nlohmann::json ReverseScoringOptions::ToJson() const {
  nlohmann::json generators = nlohmann::json::array();
  for (auto g : candidates.generators) generators.push_back(ToString(g));
  return {{"num_candidates", candidates.num_candidates},
          {"generators", generators},
          {"feasible_state_noise", candidates.feasible_state_noise},
          {"num_trials", num_trials},
          {"lambda", lambda},
          {"chunk_size", chunk_size},
          {"precision", ToString(precision)},
          {"seed", seed}};
}

const char* ToString(Precision precision) {
  return precision == Precision::kFloat32 ? "float32" : "float64";
}

Precision ParsePrecision(std::string_view text) {
  if (text == "float32") return Precision::kFloat32;
  if (text == "float64") return Precision::kFloat64;
  hpn::internal::ThrowInvalidArgument("ParsePrecision", "precision is '" + std::string(text) +
                                                            "', but must be float32 or float64.");
}

namespace {

// One network and the noise of its residual, in Scalar.
template <typename Scalar>
struct ScoredNetwork {
  models::FoldedNetwork<Scalar> network;
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> inverse_sigma;
  double log_normalizer = 0.0;
};

template <typename Scalar>
ScoredNetwork<Scalar> MakeScored(const models::RegressionNetwork& network,
                                 const models::DiagonalGaussian& noise) {
  return {models::Fold<Scalar>(network), noise.sigma().cwiseInverse().cast<Scalar>(),
          noise.log_normalizer()};
}

template <typename Scalar>
struct TypedScorer {
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  ScoredNetwork<Scalar> f;
  std::vector<ScoredNetwork<Scalar>> habits;  // one per operator
  std::optional<ScoredNetwork<Scalar>> pooled;

  // log N(target; prediction, sigma) of each column: -|r / sigma|^2 / 2 + constant.
  static void LogLikelihood(const ScoredNetwork<Scalar>& net, const Matrix& residual,
                            Eigen::Ref<Eigen::VectorXd> out) {
    out = (-Scalar(0.5) * (residual.array().colwise() * net.inverse_sigma.array()).square().colwise().sum())
              .template cast<double>()
              .transpose()
              .array() +
          net.log_normalizer;
  }
};

}  // namespace

struct CandidateScorer::Impl {
  int dz = 0, da = 0, du = 0, num_operators = 0;
  Precision precision = Precision::kFloat64;
  const models::HabitModel* habit_model = nullptr;
  const models::HabitModel* pooled_model = nullptr;
  PhysicsLogLikelihood physics_override;
  TypedScorer<float> f32;
  TypedScorer<double> f64;

  template <typename Scalar>
  void Build(const models::DynamicsModel& dynamics, const models::HabitModel& habits,
             const models::HabitModel* pooled, TypedScorer<Scalar>* s) {
    s->f = MakeScored<Scalar>(dynamics.network(), dynamics.noise());
    for (int k = 0; k < habits.num_operators(); ++k) {
      s->habits.push_back(MakeScored<Scalar>(habits.network(habits.NetworkIndex(k)), habits.noise(k)));
    }
    if (pooled) {
      s->pooled = MakeScored<Scalar>(pooled->network(0), pooled->noise(models::HabitModel::kAnyOperator));
    }
  }

  // The network inputs of operator k (or the pooled prior) for a block of candidates.
  template <typename Scalar>
  void FillHabitInputs(const models::HabitModel& model, int operator_id, const ScoringBuffers<Scalar>& b,
                       int64_t first, int64_t width, typename TypedScorer<Scalar>::Matrix* x) const {
    const int codes = model.pooled() ? model.num_operators() + 1 : 0;
    x->resize(dz + du + codes, width);
    x->topRows(dz) = b.z.middleCols(first, width);
    x->middleRows(dz, du) = b.u.middleCols(first, width);
    if (codes > 0) {
      const int code = operator_id == models::HabitModel::kAnyOperator ? model.num_operators() : operator_id;
      x->bottomRows(codes).setZero();
      x->row(dz + du + code).setOnes();
    }
  }

  template <typename Scalar>
  std::vector<CandidateScores> Score(const TypedScorer<Scalar>& s, ScoringBuffers<Scalar>& b,
                                     const std::vector<const CandidateSet*>& sets,
                                     const Eigen::MatrixXd& next_states,
                                     const Eigen::MatrixXd& commands) const {
    constexpr int64_t kBlock = 256;  // columns per pass: a 256-wide layer's block fits in L2
    const int64_t n = static_cast<int64_t>(sets.size());
    int64_t total = 0;
    for (const CandidateSet* set : sets) total += set->size();
    // All candidates side by side, each with its trial's successor and command.
    b.z.resize(dz, total);
    b.a.resize(da, total);
    b.next.resize(dz, total);
    b.u.resize(du, total);
    int64_t column = 0;
    for (int64_t i = 0; i < n; ++i) {
      const int64_t m = sets[i]->size();
      b.z.middleCols(column, m) = sets[i]->states.template cast<Scalar>();
      b.a.middleCols(column, m) = sets[i]->actions.template cast<Scalar>();
      b.next.middleCols(column, m) = next_states.col(i).template cast<Scalar>().replicate(1, m);
      b.u.middleCols(column, m) = commands.col(i).template cast<Scalar>().replicate(1, m);
      column += m;
    }
    Eigen::VectorXd physics(total), any(s.pooled ? total : 0);
    Eigen::MatrixXd habit(num_operators, total);
    Eigen::VectorXd block_ll;
    for (int64_t first = 0; first < total; first += kBlock) {
      const int64_t width = std::min(kBlock, total - first);
      block_ll.resize(width);
      if (!physics_override) {
        b.f_inputs.resize(dz + da, width);
        b.f_inputs.topRows(dz) = b.z.middleCols(first, width);
        b.f_inputs.bottomRows(da) = b.a.middleCols(first, width);
        s.f.network.ForwardBatch(b.f_inputs, &b.f);
        b.residual = b.f.output() - b.next.middleCols(first, width);
        TypedScorer<Scalar>::LogLikelihood(s.f, b.residual, physics.segment(first, width));
      }
      for (int k = 0; k < num_operators; ++k) {
        FillHabitInputs(*habit_model, k, b, first, width, &b.g_inputs);
        s.habits[k].network.ForwardBatch(b.g_inputs, &b.g);
        b.residual = b.g.output() - b.a.middleCols(first, width);
        TypedScorer<Scalar>::LogLikelihood(s.habits[k], b.residual, block_ll);
        habit.row(k).segment(first, width) = block_ll.transpose();
      }
      if (s.pooled) {
        FillHabitInputs(*pooled_model, models::HabitModel::kAnyOperator, b, first, width, &b.g_inputs);
        s.pooled->network.ForwardBatch(b.g_inputs, &b.g);
        b.residual = b.g.output() - b.a.middleCols(first, width);
        TypedScorer<Scalar>::LogLikelihood(*s.pooled, b.residual, any.segment(first, width));
      }
    }
    if (physics_override) {
      const Eigen::VectorXd l = physics_override(b.z.template cast<double>(), b.a.template cast<double>(),
                                                 b.next.template cast<double>());
      hpn::internal::CheckSizeMatch("CandidateScorer::Score", "the physics function's output",
                                    l.size(), "candidates", total);
      physics = l;
    }
    CheckScores("dynamics", physics);
    CheckScores("habit", habit);
    if (s.pooled) CheckScores("pooled habit", any);
    std::vector<CandidateScores> out(n);
    column = 0;
    for (int64_t i = 0; i < n; ++i) {
      const int64_t m = sets[i]->size();
      out[i].physics = physics.segment(column, m);
      out[i].habit = habit.middleCols(column, m);
      if (s.pooled) out[i].pooled = any.segment(column, m);
      column += m;
    }
    return out;
  }
};

CandidateScorer::CandidateScorer(const models::DynamicsModel& dynamics,
                                 const models::HabitModel& habits, const models::HabitModel* pooled,
                                 Precision precision, PhysicsLogLikelihood physics)
    : impl_(std::make_unique<Impl>()) {
  constexpr const char* kFunction = "CandidateScorer";
  hpn::internal::CheckSizeMatch(kFunction, "the habits' state_dim()", habits.state_dim(),
                                "the dynamics' state_dim()", dynamics.state_dim());
  hpn::internal::CheckSizeMatch(kFunction, "the habits' action_dim()", habits.action_dim(),
                                "the dynamics' action_dim()", dynamics.action_dim());
  if (pooled != nullptr) {
    if (!pooled->pooled()) hpn::internal::ThrowInvalidArgument(kFunction, "the pooled habit model is not pooled.");
    hpn::internal::CheckSizeMatch(kFunction, "the pooled habits' command_dim()", pooled->command_dim(),
                                  "the habits' command_dim()", habits.command_dim());
  }
  Impl& i = *impl_;
  i.dz = dynamics.state_dim();
  i.da = dynamics.action_dim();
  i.du = habits.command_dim();
  i.num_operators = habits.num_operators();
  i.precision = precision;
  i.habit_model = &habits;
  i.pooled_model = pooled;
  i.physics_override = std::move(physics);
  if (precision == Precision::kFloat32) {
    i.Build(dynamics, habits, pooled, &i.f32);
  } else {
    i.Build(dynamics, habits, pooled, &i.f64);
  }
}

CandidateScorer::~CandidateScorer() = default;

std::vector<CandidateScores> CandidateScorer::Score(const std::vector<const CandidateSet*>& sets,
                                                    const Eigen::MatrixXd& next_states,
                                                    const Eigen::MatrixXd& commands,
                                                    ScoringWorkspace* workspace) const {
  constexpr const char* kFunction = "CandidateScorer::Score";
  const Impl& i = *impl_;
  const int64_t n = static_cast<int64_t>(sets.size());
  hpn::internal::CheckSizeMatch(kFunction, "next_states.cols()", next_states.cols(), "sets", n);
  hpn::internal::CheckSizeMatch(kFunction, "commands.cols()", commands.cols(), "sets", n);
  hpn::internal::CheckSizeMatch(kFunction, "next_states.rows()", next_states.rows(),
                                "the dynamics' state_dim()", i.dz);
  hpn::internal::CheckSizeMatch(kFunction, "commands.rows()", commands.rows(),
                                "the habits' command_dim()", i.du);
  hpn::internal::CheckAllFinite(kFunction, "next_states", next_states);
  hpn::internal::CheckAllFinite(kFunction, "commands", commands);
  for (const CandidateSet* s : sets) {
    if (s->size() == 0) hpn::internal::ThrowInvalidArgument(kFunction, "a candidate set is empty.");
    hpn::internal::CheckSizeMatch(kFunction, "candidate states' rows", s->states.rows(), "state_dim", i.dz);
    hpn::internal::CheckSizeMatch(kFunction, "candidate actions' rows", s->actions.rows(), "action_dim", i.da);
    hpn::internal::CheckAllFinite(kFunction, "candidate states", s->states);
    hpn::internal::CheckAllFinite(kFunction, "candidate actions", s->actions);
  }
  ScoringWorkspace local;
  ScoringWorkspace& ws = workspace ? *workspace : local;
  return i.precision == Precision::kFloat32 ? i.Score(i.f32, ws.f32, sets, next_states, commands)
                                            : i.Score(i.f64, ws.f64, sets, next_states, commands);
}

std::vector<CandidateScores> ScoreCandidateSets(const models::DynamicsModel& dynamics,
                                                const models::HabitModel& habits,
                                                const models::HabitModel* pooled,
                                                const std::vector<const CandidateSet*>& sets,
                                                const Eigen::MatrixXd& next_states,
                                                const Eigen::MatrixXd& commands) {
  return CandidateScorer(dynamics, habits, pooled).Score(sets, next_states, commands);
}

namespace {

struct ChunkResult {
  std::vector<TrialRecord> trials;
  Eigen::MatrixXd wins;    // K x K sums (row = truth, column = prior used)
  Eigen::VectorXd counts;  // trials per true operator
};

TrialRecord Evaluate(const CandidateScores& s, int true_index, int operator_id, double lambda,
                     double chi2_limit, double truth_mahalanobis2, Eigen::MatrixXd* wins) {
  const int k = static_cast<int>(s.habit.rows());
  TrialRecord r;
  r.true_index = true_index;
  r.operator_id = operator_id;
  const Posterior physics = Posterior::FromLogJoint(s.physics);
  r.mass_physics_only = physics.Mass(true_index);
  r.top1_physics_only = physics.Argmax() == true_index;
  // log p_k(m*) for every operator's prior, compared in log space.
  Eigen::VectorXd log_mass(k);
  Eigen::VectorXd mass(k);
  Eigen::VectorXi top1(k);
  for (int j = 0; j < k; ++j) {
    const Posterior p = Posterior::FromLogJoint(s.physics + lambda * s.habit.row(j).transpose());
    log_mass[j] = p.log_probabilities()[true_index];
    mass[j] = std::exp(log_mass[j]);
    top1[j] = p.Argmax() == true_index;
  }
  r.mass_correct_habit = mass[operator_id];
  r.top1_correct_habit = top1[operator_id];
  if (k > 1) {
    r.mass_wrong_habit = (mass.sum() - mass[operator_id]) / (k - 1);
    r.top1_wrong_habit = static_cast<double>(top1.sum() - top1[operator_id]) / (k - 1);
  }
  for (int j = 0; j < k; ++j) {
    const double win = log_mass[operator_id] > log_mass[j]    ? 1.0
                       : log_mass[operator_id] == log_mass[j] ? 0.5
                                                              : 0.0;
    (*wins)(operator_id, j) += win;
    if (j != operator_id) r.wins += win;
  }
  r.mass_pooled_habit = kNaN;
  if (s.pooled.size() > 0) {
    const Posterior p = Posterior::FromLogJoint(s.physics + lambda * s.pooled);
    r.mass_pooled_habit = p.Mass(true_index);
    r.top1_pooled_habit = p.Argmax() == true_index;
  }
  r.gt_feasible = truth_mahalanobis2 <= chi2_limit;
  return r;
}

}  // namespace

ReverseScoringResult ScoreReverse(const models::DynamicsModel& dynamics,
                                  const models::HabitModel& habits, const models::HabitModel* pooled,
                                  const Dataset& test, const ReverseScoringOptions& options) {
  constexpr const char* kFunction = "ScoreReverse";
  options.Validate();
  const DatasetMetadata& md = test.metadata;
  if (dynamics.state_dim() != md.state.size() || dynamics.action_dim() != md.action.size()) {
    hpn::internal::ThrowInvalidArgument(kFunction,
                                        "the dynamics model's dimensions disagree with the data.");
  }
  if (habits.state_dim() != md.state.size() || habits.command_dim() != md.command.size() ||
      habits.action_dim() != md.action.size()) {
    hpn::internal::ThrowInvalidArgument(kFunction,
                                        "the habit model's dimensions disagree with the data.");
  }
  if (habits.num_operators() != md.num_operators()) {
    hpn::internal::ThrowInvalidArgument(
        kFunction, "the habit model knows " + std::to_string(habits.num_operators()) +
                       " operators, the data has " + std::to_string(md.num_operators()) + ".");
  }
  if (pooled != nullptr && !pooled->pooled()) {
    hpn::internal::ThrowInvalidArgument(kFunction, "the pooled habit model is not pooled.");
  }
  const TransitionTable table = test.Flatten();
  const CandidateSampler sampler(table, dynamics, pooled, md.dt, options.candidates);
  const CandidateScorer scorer(dynamics, habits, pooled, options.precision, options.physics);

  // Targets: a seeded sample of the test transitions.
  std::vector<int64_t> targets(table.size());
  std::iota(targets.begin(), targets.end(), 0);
  std::mt19937_64 rng(DeriveSeed(options.seed, 0));
  Shuffle(targets, rng);
  targets.resize(std::min<int64_t>(options.num_trials, table.size()));
  const int64_t num_trials = static_cast<int64_t>(targets.size());
  const int64_t num_chunks = (num_trials + options.chunk_size - 1) / options.chunk_size;

  const int k = habits.num_operators();
  const double chi2_limit = boost::math::quantile(
      boost::math::chi_squared(static_cast<double>(dynamics.state_dim())), 0.99);
  std::vector<ChunkResult> chunks(num_chunks);
  std::mutex progress_mutex;
  int64_t done = 0;
  tbb::enumerable_thread_specific<ScoringWorkspace> workspaces;
  tbb::parallel_for(int64_t{0}, num_chunks, [&](int64_t c) {
    std::mt19937_64 chunk_rng(DeriveSeed(options.seed, 1 + c));
    const int64_t first = c * options.chunk_size;
    const int64_t last = std::min(first + options.chunk_size, num_trials);
    std::vector<CandidateSet> sets;
    Eigen::MatrixXd next(table.next_states.rows(), last - first), u(table.commands.rows(), last - first);
    for (int64_t t = first; t < last; ++t) {
      sets.push_back(sampler.Sample(targets[t], chunk_rng));
      next.col(t - first) = table.next_states.col(targets[t]);
      u.col(t - first) = table.commands.col(targets[t]);
    }
    std::vector<const CandidateSet*> pointers;
    for (const CandidateSet& s : sets) pointers.push_back(&s);
    const std::vector<CandidateScores> scores = scorer.Score(pointers, next, u, &workspaces.local());
    Eigen::MatrixXd true_states(table.states.rows(), last - first), true_actions(table.actions.rows(), last - first);
    for (int64_t t = first; t < last; ++t) {
      true_states.col(t - first) = table.states.col(targets[t]);
      true_actions.col(t - first) = table.actions.col(targets[t]);
    }
    const Eigen::MatrixXd f_prediction = dynamics.PredictBatch(true_states, true_actions);
    ChunkResult& out = chunks[c];
    out.wins = Eigen::MatrixXd::Zero(k, k);
    out.counts = Eigen::VectorXd::Zero(k);
    for (int64_t t = first; t < last; ++t) {
      const int64_t i = t - first;
      const int64_t target = targets[t];
      // F is f's chi-square region, whatever l_phys the posterior uses.
      const double mahalanobis2 =
          (f_prediction.col(i) - next.col(i)).cwiseQuotient(dynamics.noise().sigma()).squaredNorm();
      TrialRecord r = Evaluate(scores[i], sets[i].true_index, table.operator_ids[target],
                               options.lambda, chi2_limit, mahalanobis2, &out.wins);
      r.trial = t;
      r.transition = target;
      r.task_id = table.task_ids[target];
      r.solver_failures = sets[i].solver_failures;
      out.counts[r.operator_id] += 1;
      out.trials.push_back(r);
    }
    if (options.progress) {
      const std::lock_guard<std::mutex> lock(progress_mutex);
      done += last - first;
      options.progress(done, num_trials);
    }
  });

  // Reduce in chunk order: the same sums whatever the thread count.
  ReverseScoringResult result;
  result.num_operators = k;
  result.num_candidates = options.candidates.num_candidates;
  result.top1_chance = 1.0 / options.candidates.num_candidates;
  Eigen::MatrixXd wins = Eigen::MatrixXd::Zero(k, k);
  Eigen::VectorXd counts = Eigen::VectorXd::Zero(k);
  double pooled_sum = 0.0, pooled_top1 = 0.0, wins_sum = 0.0;
  for (const ChunkResult& c : chunks) {
    wins += c.wins;
    counts += c.counts;
    for (const TrialRecord& r : c.trials) {
      result.mass_gt_physics_only += r.mass_physics_only;
      result.mass_gt_correct_habit += r.mass_correct_habit;
      result.mass_gt_wrong_habit += r.mass_wrong_habit;
      result.top1_physics_only += r.top1_physics_only;
      result.top1_correct_habit += r.top1_correct_habit;
      result.top1_wrong_habit += r.top1_wrong_habit;
      result.gt_feasible += r.gt_feasible;
      result.solver_failures += r.solver_failures;
      wins_sum += r.wins;
      if (pooled != nullptr) {
        pooled_sum += r.mass_pooled_habit;
        pooled_top1 += r.top1_pooled_habit;
      }
      result.trials.push_back(r);
    }
  }
  const double n = static_cast<double>(num_trials);
  result.mass_gt_physics_only /= n;
  result.mass_gt_correct_habit /= n;
  result.mass_gt_wrong_habit /= n;
  result.top1_physics_only /= n;
  result.top1_correct_habit /= n;
  result.top1_wrong_habit /= n;
  result.gt_feasible /= n;
  result.mass_lift = result.mass_gt_correct_habit - result.mass_gt_physics_only;
  result.win_rate = k > 1 ? wins_sum / (n * (k - 1)) : kNaN;
  result.mass_gt_pooled_habit = pooled != nullptr ? pooled_sum / n : kNaN;
  result.top1_pooled_habit = pooled != nullptr ? pooled_top1 / n : kNaN;
  result.win_matrix = wins;
  for (int i = 0; i < k; ++i) {
    result.win_matrix.row(i) = counts[i] > 0 ? Eigen::RowVectorXd(wins.row(i) / counts[i])
                                             : Eigen::RowVectorXd::Constant(k, kNaN);
  }
  return result;
}

nlohmann::json ReverseScoringResult::ToJson() const {
  nlohmann::json matrix = nlohmann::json::array();
  for (int i = 0; i < win_matrix.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (int j = 0; j < win_matrix.cols(); ++j) row.push_back(NumberOrNull(win_matrix(i, j)));
    matrix.push_back(row);
  }
  return {{"mass_gt",
           {{"physics_only", mass_gt_physics_only},
            {"correct_habit", mass_gt_correct_habit},
            {"wrong_habit", mass_gt_wrong_habit},
            {"pooled_habit", NumberOrNull(mass_gt_pooled_habit)}}},
          {"mass_lift", mass_lift},
          {"win_rate", NumberOrNull(win_rate)},
          {"win_matrix", matrix},
          {"top1",
           {{"physics_only", top1_physics_only},
            {"correct_habit", top1_correct_habit},
            {"wrong_habit", top1_wrong_habit},
            {"pooled_habit", NumberOrNull(top1_pooled_habit)},
            {"chance", top1_chance}}},
          {"gt_feasible", gt_feasible},
          {"num_trials", static_cast<int64_t>(trials.size())},
          {"num_candidates", num_candidates},
          {"num_operators", num_operators},
          {"solver_failures", solver_failures}};
}

OperatorIdentification IdentifyOperators(const models::HabitModel& habits, const Dataset& test) {
  const int k = habits.num_operators();
  OperatorIdentification out;
  out.chance = 1.0 / k;
  out.confusion = Eigen::MatrixXi::Zero(k, k);
  int64_t correct = 0;
  for (const Episode& e : test.episodes) {
    Eigen::VectorXd total(k);
    for (int j = 0; j < k; ++j) total[j] = habits.LogLikelihood(j, e.states, e.commands, e.actions).sum();
    Eigen::Index best = 0;
    total.maxCoeff(&best);
    if (e.operator_id >= 0 && e.operator_id < k) out.confusion(e.operator_id, best) += 1;
    correct += best == e.operator_id;
    out.num_episodes += 1;
  }
  out.top1 = out.num_episodes ? static_cast<double>(correct) / out.num_episodes : 0.0;
  return out;
}

nlohmann::json OperatorIdentification::ToJson() const {
  nlohmann::json confusion_rows = nlohmann::json::array();
  for (int i = 0; i < confusion.rows(); ++i) {
    std::vector<int> row(confusion.cols());
    for (int j = 0; j < confusion.cols(); ++j) row[j] = confusion(i, j);
    confusion_rows.push_back(row);
  }
  return {{"operator_id_top1", top1},
          {"chance", chance},
          {"num_episodes", num_episodes},
          {"confusion", confusion_rows}};
}

}  // namespace hpn::inference
