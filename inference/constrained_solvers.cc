#include "hpn/inference/constrained_solvers.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <lemon/network_simplex.h>
#include <lemon/smart_graph.h>

#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <memory>
#include <numeric>
#include <tuple>
#include <string>

#include "cost_functions.h"
#include "hpn/inference/factors.h"
#include "hpn/internal/check.h"

namespace hpn::inference {

namespace {

using Ipopt::Index;
using Ipopt::Number;
constexpr Number kInfinity = 2e19;

const char* StatusName(Ipopt::SolverReturn status) {
  switch (status) {
    case Ipopt::SUCCESS: return "Solve_Succeeded";
    case Ipopt::MAXITER_EXCEEDED: return "Maximum_Iterations_Exceeded";
    case Ipopt::CPUTIME_EXCEEDED: return "Maximum_CpuTime_Exceeded";
    case Ipopt::STOP_AT_TINY_STEP: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::STOP_AT_ACCEPTABLE_POINT: return "Solved_To_Acceptable_Level";
    case Ipopt::FEASIBLE_POINT_FOUND: return "Feasible_Point_Found";
    case Ipopt::LOCAL_INFEASIBILITY: return "Infeasible_Problem_Detected";
    case Ipopt::USER_REQUESTED_STOP: return "User_Requested_Stop";
    case Ipopt::DIVERGING_ITERATES: return "Diverging_Iterates";
    case Ipopt::RESTORATION_FAILURE: return "Restoration_Failed";
    case Ipopt::ERROR_IN_STEP_COMPUTATION: return "Error_In_Step_Computation";
    case Ipopt::INVALID_NUMBER_DETECTED: return "Invalid_Number_Detected";
    case Ipopt::TOO_FEW_DEGREES_OF_FREEDOM: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::INVALID_OPTION: return "Invalid_Option";
    case Ipopt::OUT_OF_MEMORY: return "Insufficient_Memory";
    case Ipopt::INTERNAL_ERROR: return "Internal_Error";
    case Ipopt::UNASSIGNED: return "Unassigned";
  }
  return "Unknown";
}

// What finalize_solution hands back, for the caller to read after OptimizeTNLP.
struct Outcome {
  std::vector<double> x;
  Ipopt::SolverReturn status = Ipopt::UNASSIGNED;
  double objective = 0.0;
};

// A TNLP that records its solution into an Outcome.
class RecordingNlp : public Ipopt::TNLP {
 public:
  explicit RecordingNlp(Outcome* outcome) : outcome_(outcome) {}
  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number objective,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    outcome_->status = status;
    outcome_->x.assign(x, x + n);
    outcome_->objective = objective;
  }

 private:
  Outcome* outcome_;
};

IpoptSummary RunIpopt(const Ipopt::SmartPtr<Ipopt::TNLP>& nlp, const Outcome& outcome,
                      int max_iterations, double tolerance, bool limited_memory) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetIntegerValue("max_iter", max_iterations);
  app->Options()->SetNumericValue("tol", tolerance);
  if (limited_memory) app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  // Keep iterates strictly inside the bounds (the entropy's log needs W > 0).
  app->Options()->SetNumericValue("bound_relax_factor", 0.0);
  IpoptSummary summary;
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    summary.status = "Initialization_Failed";
    return summary;
  }
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(nlp);
  summary.converged = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
  summary.status = StatusName(outcome.status);
  summary.objective = outcome.objective;
  Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics();
  summary.iterations = Ipopt::IsValid(stats) ? stats->IterationCount() : 0;
  return summary;
}

// (a): x = [z; a]; f(x) = |r_hab|^2 / 2 + |r_prior|^2 / 2; g(x) = |r_phys|^2 <= radius^2.
// Every callback catches: no exception crosses into Ipopt.
class FeasiblePastNlp : public RecordingNlp {
 public:
  FeasiblePastNlp(std::unique_ptr<ceres::CostFunction> physics,
                  std::unique_ptr<ceres::CostFunction> habit,
                  std::unique_ptr<ceres::CostFunction> prior, int dz, int da,
                  Eigen::VectorXd lower, Eigen::VectorXd upper, Eigen::VectorXd start,
                  double radius2, Outcome* outcome)
      : RecordingNlp(outcome), physics_(std::move(physics)), habit_(std::move(habit)),
        prior_(std::move(prior)), dz_(dz), da_(da), lower_(std::move(lower)),
        upper_(std::move(upper)), start_(std::move(start)), radius2_(radius2) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& style) override {
    n = dz_ + da_;
    m = 1;
    nnz_jac_g = n;
    nnz_h_lag = 0;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index, Number* g_l, Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = lower_[i];
      x_u[i] = upper_[i];
    }
    g_l[0] = -kInfinity;
    g_u[0] = radius2_;
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    if (init_x) {
      for (Index i = 0; i < n; ++i) x[i] = start_[i];
    }
    return true;
  }
  bool eval_f(Index, const Number* x, bool, Number& f) override {
    try {
      double hab = 0.0, pri = 0.0;
      if (!Squared(*habit_, x, &hab, nullptr, 2) || !Squared(*prior_, x, &pri, nullptr, 1)) return false;
      f = 0.5 * (hab + pri);
      return std::isfinite(f);
    } catch (...) {
      return false;
    }
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* grad) override {
    try {
      std::vector<double> g_hab(n, 0.0), g_pri(n, 0.0);
      double unused;
      if (!Squared(*habit_, x, &unused, g_hab.data(), 2) || !Squared(*prior_, x, &unused, g_pri.data(), 1)) {
        return false;
      }
      for (Index i = 0; i < n; ++i) grad[i] = 0.5 * (g_hab[i] + g_pri[i]);
      return true;
    } catch (...) {
      return false;
    }
  }
  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    try {
      return Squared(*physics_, x, &g[0], nullptr, 2) && std::isfinite(g[0]);
    } catch (...) {
      return false;
    }
  }
  bool eval_jac_g(Index n, const Number* x, bool, Index, Index, Index* rows, Index* cols,
                  Number* values) override {
    try {
      if (values == nullptr) {
        for (Index i = 0; i < n; ++i) {
          rows[i] = 0;
          cols[i] = i;
        }
        return true;
      }
      double unused;
      return Squared(*physics_, x, &unused, values, 2);
    } catch (...) {
      return false;
    }
  }

 private:
  // |r|^2 of a cost over `blocks` leading blocks of x (1: state only, 2: state and
  // action), and, if gradient is not null, d|r|^2/dx into it (zeros elsewhere).
  bool Squared(const ceres::CostFunction& cost, const Number* x, double* value, double* gradient,
               int blocks) const {
    const int residuals = cost.num_residuals();
    std::vector<double> r(residuals), jz(residuals * dz_), ja(residuals * da_);
    const double* parameters[] = {x, x + dz_};
    double* jacobians[] = {jz.data(), ja.data()};
    if (!cost.Evaluate(parameters, r.data(), gradient ? jacobians : nullptr)) return false;
    *value = 0.0;
    for (double v : r) *value += v * v;
    if (gradient) {
      for (int j = 0; j < dz_ + da_; ++j) gradient[j] = 0.0;
      for (int i = 0; i < residuals; ++i) {
        for (int j = 0; j < dz_; ++j) gradient[j] += 2.0 * r[i] * jz[i * dz_ + j];
        if (blocks == 2) {
          for (int j = 0; j < da_; ++j) gradient[dz_ + j] += 2.0 * r[i] * ja[i * da_ + j];
        }
      }
    }
    return true;
  }

  std::unique_ptr<ceres::CostFunction> physics_, habit_, prior_;
  int dz_, da_;
  Eigen::VectorXd lower_, upper_, start_;
  double radius2_;
};

Eigen::VectorXd BoundOrInfinity(const Eigen::VectorXd& bound, int size, double infinity,
                                const char* name) {
  if (bound.size() == 0) return Eigen::VectorXd::Constant(size, infinity);
  hpn::internal::CheckSizeMatch("SolveFeasiblePast", name, bound.size(), "its dimension", size);
  return bound;
}

}  // namespace

nlohmann::json IpoptSummary::ToJson() const {
  return {{"converged", converged}, {"status", status}, {"iterations", iterations},
          {"objective", objective}};
}

FeasiblePast SolveFeasiblePast(const models::DynamicsModel& dynamics, const models::HabitModel& habit,
                               int operator_id, const Eigen::VectorXd& next_state,
                               const Eigen::VectorXd& command, const Eigen::VectorXd& reference_state,
                               const Eigen::VectorXd& initial_state,
                               const Eigen::VectorXd& initial_action,
                               const FeasiblePastOptions& options) {
  constexpr const char* kFunction = "SolveFeasiblePast";
  const int dz = dynamics.state_dim(), da = dynamics.action_dim();
  for (const auto& [name, v, size] :
       {std::tuple{"next_state", &next_state, dz}, std::tuple{"reference_state", &reference_state, dz},
        std::tuple{"initial_state", &initial_state, dz}, std::tuple{"initial_action", &initial_action, da},
        std::tuple{"command", &command, habit.command_dim()}}) {
    hpn::internal::CheckSizeMatch(kFunction, name, v->size(), "the model's dimension", size);
    hpn::internal::CheckAllFinite(kFunction, name, *v);
  }
  hpn::internal::CheckInRange(kFunction, "chi2_probability", options.chi2_probability, 1e-6, 1 - 1e-12);
  hpn::internal::CheckPositive(kFunction, "prior_sigma", options.prior_sigma);
  Eigen::VectorXd lower(dz + da), upper(dz + da), start(dz + da);
  lower << BoundOrInfinity(options.state_lower, dz, -kInfinity, "state_lower"),
      BoundOrInfinity(options.action_lower, da, -kInfinity, "action_lower");
  upper << BoundOrInfinity(options.state_upper, dz, kInfinity, "state_upper"),
      BoundOrInfinity(options.action_upper, da, kInfinity, "action_upper");
  if (!(lower.array() <= upper.array()).all()) {
    hpn::internal::ThrowDomainError(kFunction, "a lower bound exceeds its upper bound.");
  }
  // Start inside the bounds.
  start << initial_state, initial_action;
  start = start.cwiseMax(lower).cwiseMin(upper);

  using Physics = PhysicsFactor<models::DynamicsModel>;
  using Habit = HabitFactor<OperatorHabit>;
  const OperatorHabit operator_habit(habit, operator_id);
  FeasiblePast out;
  out.radius2 = boost::math::quantile(boost::math::chi_squared(dz), options.chi2_probability);
  Outcome outcome;
  Ipopt::SmartPtr<Ipopt::TNLP> nlp = new FeasiblePastNlp(
      std::unique_ptr<ceres::CostFunction>(internal::DynamicCost(
          new internal::StateActionCost<Physics>{Physics(dynamics, next_state, dynamics.noise().sigma())},
          {dz, da}, dz)),
      std::unique_ptr<ceres::CostFunction>(internal::DynamicCost(
          new internal::StateActionCost<Habit>{Habit(operator_habit, command, operator_habit.sigma())},
          {dz, da}, da)),
      std::unique_ptr<ceres::CostFunction>(internal::DynamicCost(
          new internal::StatePriorCost{reference_state, options.prior_sigma}, {dz}, dz)),
      dz, da, lower, upper, start, out.radius2, &outcome);
  out.summary = RunIpopt(nlp, outcome, options.max_iterations, options.tolerance, true);
  if (outcome.x.empty()) outcome.x.assign(start.data(), start.data() + start.size());
  out.state = Eigen::Map<const Eigen::VectorXd>(outcome.x.data(), dz);
  out.action = Eigen::Map<const Eigen::VectorXd>(outcome.x.data() + dz, da);
  const Eigen::VectorXd r =
      (dynamics.PredictBatch(out.state, out.action) - next_state).cwiseQuotient(dynamics.noise().sigma());
  out.mahalanobis2 = r.squaredNorm();
  return out;
}

namespace {

// (b): x = W row-major (episode i, operator k at i * K + k).
class AssignmentNlp : public RecordingNlp {
 public:
  AssignmentNlp(Eigen::MatrixXd log_likelihood, double tau, std::vector<double> counts, Outcome* outcome)
      : RecordingNlp(outcome), l_(std::move(log_likelihood)), tau_(tau), counts_(std::move(counts)) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& style) override {
    n = static_cast<Index>(l_.size());
    m = static_cast<Index>(l_.rows() + counts_.size());
    nnz_jac_g = n * (counts_.empty() ? 1 : 2);
    nnz_h_lag = n;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l, Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = 0.0;
      x_u[i] = 1.0;
    }
    for (Index j = 0; j < m; ++j) g_l[j] = g_u[j] = j < l_.rows() ? 1.0 : counts_[j - l_.rows()];
    return true;
  }
  bool get_starting_point(Index n, bool, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    // W_ik = n_k / E meets both marginals; uniform when the counts are unknown.
    const Index k = static_cast<Index>(l_.cols());
    for (Index i = 0; i < n; ++i) {
      x[i] = counts_.empty() ? 1.0 / k : counts_[i % k] / static_cast<double>(l_.rows());
      x[i] = std::max(x[i], 1e-6);
    }
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& f) override {
    f = 0.0;
    const Index k = static_cast<Index>(l_.cols());
    for (Index i = 0; i < n; ++i) {
      const double w = std::max(x[i], 1e-300);
      f += -w * l_(i / k, i % k) + tau_ * w * std::log(w);
    }
    return std::isfinite(f);
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* grad) override {
    const Index k = static_cast<Index>(l_.cols());
    for (Index i = 0; i < n; ++i) {
      grad[i] = -l_(i / k, i % k) + tau_ * (std::log(std::max(x[i], 1e-300)) + 1.0);
    }
    return true;
  }
  bool eval_g(Index, const Number* x, bool, Index m, Number* g) override {
    const Index e = static_cast<Index>(l_.rows()), k = static_cast<Index>(l_.cols());
    for (Index j = 0; j < m; ++j) g[j] = 0.0;
    for (Index i = 0; i < e; ++i) {
      for (Index c = 0; c < k; ++c) {
        g[i] += x[i * k + c];
        if (!counts_.empty()) g[e + c] += x[i * k + c];
      }
    }
    return true;
  }
  bool eval_jac_g(Index n, const Number*, bool, Index, Index, Index* rows, Index* cols,
                  Number* values) override {
    const Index e = static_cast<Index>(l_.rows()), k = static_cast<Index>(l_.cols());
    if (values == nullptr) {
      for (Index i = 0; i < n; ++i) {
        rows[i] = i / k;
        cols[i] = i;
        if (!counts_.empty()) {
          rows[n + i] = e + i % k;
          cols[n + i] = i;
        }
      }
    } else {
      for (Index i = 0; i < (counts_.empty() ? n : 2 * n); ++i) values[i] = 1.0;
    }
    return true;
  }
  bool eval_h(Index n, const Number* x, bool, Number obj_factor, Index, const Number*, bool, Index,
              Index* rows, Index* cols, Number* values) override {
    for (Index i = 0; i < n; ++i) {
      if (values == nullptr) {
        rows[i] = cols[i] = i;
      } else {
        values[i] = obj_factor * tau_ / std::max(x[i], 1e-300);
      }
    }
    return true;
  }

 private:
  Eigen::MatrixXd l_;
  double tau_;
  std::vector<double> counts_;
};

}  // namespace

std::vector<int> BestLabelMatching(const std::vector<int>& labels, const std::vector<int>& truth,
                                   int num_labels) {
  hpn::internal::CheckSizeMatch("BestLabelMatching", "labels", labels.size(), "truth", truth.size());
  // Agreements[label][true label]; a min-cost flow of one unit per label picks the
  // permutation with the most agreements.
  std::vector<std::vector<int64_t>> agree(num_labels, std::vector<int64_t>(num_labels, 0));
  for (size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] >= 0 && labels[i] < num_labels && truth[i] >= 0 && truth[i] < num_labels) {
      ++agree[labels[i]][truth[i]];
    }
  }
  lemon::SmartDigraph graph;
  std::vector<lemon::SmartDigraph::Node> left, right;
  for (int i = 0; i < num_labels; ++i) left.push_back(graph.addNode());
  for (int i = 0; i < num_labels; ++i) right.push_back(graph.addNode());
  lemon::SmartDigraph::ArcMap<int64_t> cost(graph);
  std::vector<std::vector<lemon::SmartDigraph::Arc>> arcs(num_labels);
  for (int i = 0; i < num_labels; ++i) {
    for (int j = 0; j < num_labels; ++j) {
      arcs[i].push_back(graph.addArc(left[i], right[j]));
      cost[arcs[i][j]] = -agree[i][j];
    }
  }
  lemon::SmartDigraph::NodeMap<int64_t> supply(graph);
  for (int i = 0; i < num_labels; ++i) {
    supply[left[i]] = 1;
    supply[right[i]] = -1;
  }
  lemon::NetworkSimplex<lemon::SmartDigraph, int64_t, int64_t> simplex(graph);
  simplex.costMap(cost).supplyMap(supply);
  if (simplex.run() != lemon::NetworkSimplex<lemon::SmartDigraph, int64_t, int64_t>::OPTIMAL) {
    throw std::runtime_error("BestLabelMatching: the assignment problem had no optimal solution.");
  }
  std::vector<int> mapping(num_labels, 0);
  for (int i = 0; i < num_labels; ++i) {
    for (int j = 0; j < num_labels; ++j) {
      if (simplex.flow(arcs[i][j]) > 0) mapping[i] = j;
    }
  }
  return mapping;
}

Assignment AssignOperators(const Eigen::MatrixXd& log_likelihood, const std::vector<int>& truth,
                           const AssignmentOptions& options) {
  constexpr const char* kFunction = "AssignOperators";
  const int e = static_cast<int>(log_likelihood.rows()), k = static_cast<int>(log_likelihood.cols());
  if (e == 0 || k == 0) hpn::internal::ThrowInvalidArgument(kFunction, "the likelihood matrix is empty.");
  hpn::internal::CheckAllFinite(kFunction, "log_likelihood", log_likelihood);
  hpn::internal::CheckPositive(kFunction, "tau", options.tau);
  if (!truth.empty()) hpn::internal::CheckSizeMatch(kFunction, "truth", truth.size(), "episodes", e);
  if (!options.known_counts.empty()) {
    hpn::internal::CheckSizeMatch(kFunction, "known_counts", options.known_counts.size(), "operators", k);
    const double total = std::accumulate(options.known_counts.begin(), options.known_counts.end(), 0.0);
    if (std::abs(total - e) > 1e-9) {
      hpn::internal::ThrowInvalidArgument(kFunction, "known_counts sum to " +
                                                         hpn::internal::FormatValue(total) +
                                                         ", but there are " + std::to_string(e) +
                                                         " episodes.");
    }
  }
  // Subtracting each row's maximum changes the objective by a constant (rows sum to one)
  // and keeps the numbers small.
  const Eigen::MatrixXd centred = log_likelihood.colwise() - log_likelihood.rowwise().maxCoeff();
  Outcome outcome;
  Ipopt::SmartPtr<Ipopt::TNLP> nlp = new AssignmentNlp(centred, options.tau, options.known_counts, &outcome);
  Assignment out;
  out.summary = RunIpopt(nlp, outcome, options.max_iterations, options.tolerance, false);
  out.weights = Eigen::MatrixXd::Constant(e, k, 1.0 / k);
  if (outcome.x.size() == static_cast<size_t>(e) * k) {
    for (int i = 0; i < e; ++i) {
      for (int c = 0; c < k; ++c) out.weights(i, c) = outcome.x[static_cast<size_t>(i) * k + c];
    }
  }
  for (int i = 0; i < e; ++i) {
    Eigen::Index best = 0;
    out.weights.row(i).maxCoeff(&best);
    out.hard.push_back(static_cast<int>(best));
  }
  out.matched = out.hard;
  if (!truth.empty()) {
    const std::vector<int> mapping = BestLabelMatching(out.hard, truth, k);
    int correct = 0;
    for (int i = 0; i < e; ++i) {
      out.matched[i] = mapping[out.hard[i]];
      correct += out.matched[i] == truth[i];
    }
    out.accuracy = static_cast<double>(correct) / e;
  }
  return out;
}

nlohmann::json Assignment::ToJson() const {
  nlohmann::json w = nlohmann::json::array();
  for (int i = 0; i < weights.rows(); ++i) {
    std::vector<double> row(weights.cols());
    for (int c = 0; c < weights.cols(); ++c) row[c] = weights(i, c);
    w.push_back(row);
  }
  return {{"weights", w}, {"hard", hard}, {"matched", matched}, {"accuracy", accuracy},
          {"ipopt", summary.ToJson()}};
}

Eigen::MatrixXd EpisodeLogLikelihoods(const models::HabitModel& habits, const Dataset& data) {
  Eigen::MatrixXd l(data.episodes.size(), habits.num_operators());
  for (size_t i = 0; i < data.episodes.size(); ++i) {
    const Episode& ep = data.episodes[i];
    for (int k = 0; k < habits.num_operators(); ++k) {
      l(i, k) = habits.LogLikelihood(k, ep.states, ep.commands, ep.actions).sum();
    }
  }
  return l;
}

}  // namespace hpn::inference
