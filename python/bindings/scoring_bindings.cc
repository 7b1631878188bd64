// The Python bindings of reverse scoring: hpn's own scorer on hpn models (the report of
// `hpn score` as a dict) and the posterior metrics of log-likelihoods a caller computed
// with any model (hpn/studies/posterior_metrics.h). The Python package's wrappers
// (python/hpn/__init__.py) take paths or objects and label arrays.
#include <pybind11/stl.h>

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "hpn/studies/posterior_metrics.h"
#include "hpn/studies/progress_bars.h"
#include "hpn/studies/reverse_scoring_study.h"
#include "py_support.h"

namespace hpn::python {

namespace {

using IntArray = py::array_t<int64_t, py::array::c_style | py::array::forcecast>;

py::object Score(const PyDataset& data, const PyDynamics& dynamics, const PyHabits& habits,
                 const std::optional<PyHabits>& pooled, const std::map<std::string, std::string>& sources,
                 const std::vector<uint64_t>& seeds, std::optional<int> candidates,
                 std::optional<std::string> generators, std::optional<int> trials, std::optional<double> lam,
                 std::optional<std::string> precision, std::optional<int> chunk,
                 std::optional<double> ambiguity_scale, std::optional<int> other_operator_draws,
                 std::optional<double> map_lambda, std::optional<double> map_prior_sigma,
                 std::optional<int> neighbour_tries, std::optional<double> feasible_probability,
                 std::optional<int> solver_iterations, std::optional<int> bootstrap,
                 std::optional<double> interval_level, bool quiet) {
  inference::ReverseScoringOptions options;
  inference::CandidateOptions& c = options.candidates;
  SetIfGiven(c.num_candidates, candidates);
  if (generators) c.generators = inference::ParseCandidateGenerators(*generators);
  SetIfGiven(c.ambiguity_scale, ambiguity_scale);
  SetIfGiven(c.other_operator_draws, other_operator_draws);
  SetIfGiven(c.map_lambda, map_lambda);
  SetIfGiven(c.map_prior_sigma, map_prior_sigma);
  SetIfGiven(c.neighbour_tries, neighbour_tries);
  SetIfGiven(c.feasible_probability, feasible_probability);
  SetIfGiven(c.solver.max_iterations, solver_iterations);
  SetIfGiven(options.num_trials, trials);
  SetIfGiven(options.lambda, lam);
  SetIfGiven(options.chunk_size, chunk);
  if (precision) options.precision = inference::ParsePrecision(*precision);
  options.Validate();
  studies::IntervalOptions intervals;
  SetIfGiven(intervals.resamples, bootstrap);
  SetIfGiven(intervals.level, interval_level);
  intervals.Validate();
  nlohmann::json report;
  {
    py::gil_scoped_release release;
    studies::ProgressBars bars(!quiet);
    std::optional<inference::HabitsView> pooled_view;
    if (pooled) pooled_view = pooled->model;
    report = studies::ScoreOverSeeds({dynamics.model, habits.model, pooled_view}, data.dataset(), options, seeds,
                                     intervals, bars.Context("python hpn.score"))
                 .report;
  }
  nlohmann::json& config = report["config"];
  for (const char* key : {"data", "dynamics", "habits", "pooled_habits"}) {
    const auto it = sources.find(key);
    config[key] = it == sources.end() ? std::string() : it->second;
  }
  config["physics"] = "gaussian";
  return ToPython(report);
}

// One trial's slice of a (T, M[, K]) array as hpn's K x M (or M) scores.
py::object PosteriorMetrics(const DoubleArray& log_physics, const DoubleArray& log_habit, const IntArray& true_index,
                            const IntArray& operator_ids, const std::optional<DoubleArray>& log_pooled,
                            const std::optional<DoubleArray>& mahalanobis2, const std::optional<IntArray>& generator,
                            const std::vector<std::string>& generator_names, const std::optional<IntArray>& episode,
                            double lam, std::optional<int> state_dim, double feasible_probability, int bootstrap,
                            double interval_level) {
  const auto shape = [](const py::array& a) {
    std::string s = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
    return s + (a.ndim() == 1 ? ",)" : ")");
  };
  if (log_physics.ndim() != 2) {
    throw std::invalid_argument("posterior_metrics: log_physics is " + shape(log_physics) +
                                ", but must be (T, M): trials x candidates");
  }
  const py::ssize_t t_count = log_physics.shape(0), m_count = log_physics.shape(1);
  if (log_habit.ndim() != 3 || log_habit.shape(0) != t_count || log_habit.shape(1) != m_count) {
    throw std::invalid_argument("posterior_metrics: log_habit is " + shape(log_habit) + ", but must be (" +
                                std::to_string(t_count) + ", " + std::to_string(m_count) +
                                ", K): trials x candidates x operators");
  }
  const auto check_matrix = [&](const std::optional<py::array>& a, const char* name) {
    if (a && (a->ndim() != 2 || a->shape(0) != t_count || a->shape(1) != m_count)) {
      throw std::invalid_argument(std::string("posterior_metrics: ") + name + " is " + shape(*a) + ", but must be (" +
                                  std::to_string(t_count) + ", " + std::to_string(m_count) + ") like log_physics");
    }
  };
  const auto check_vector = [&](const std::optional<py::array>& a, const char* name) {
    if (a && (a->ndim() != 1 || a->shape(0) != t_count)) {
      throw std::invalid_argument(std::string("posterior_metrics: ") + name + " is " + shape(*a) + ", but must be (" +
                                  std::to_string(t_count) + ",): one per trial");
    }
  };
  check_vector(true_index, "true_index");
  check_vector(operator_ids, "operator");
  check_matrix(log_pooled ? std::optional<py::array>(*log_pooled) : std::nullopt, "log_pooled");
  check_matrix(mahalanobis2 ? std::optional<py::array>(*mahalanobis2) : std::nullopt, "mahalanobis2");
  check_matrix(generator ? std::optional<py::array>(*generator) : std::nullopt, "generator");
  check_vector(episode ? std::optional<py::array>(*episode) : std::nullopt, "episode");
  if (mahalanobis2 && !state_dim) {
    throw std::invalid_argument("posterior_metrics: mahalanobis2 needs state_dim (dim z, F's chi-square degrees of freedom)");
  }

  const py::ssize_t k_count = log_habit.shape(2);
  studies::GivenScores given;
  given.trials.resize(t_count);
  const auto physics = log_physics.unchecked<2>();
  const auto habit = log_habit.unchecked<3>();
  for (py::ssize_t t = 0; t < t_count; ++t) {
    inference::CandidateScores& s = given.trials[t];
    s.physics.resize(m_count);
    s.habit.resize(k_count, m_count);
    for (py::ssize_t m = 0; m < m_count; ++m) {
      s.physics[m] = physics(t, m);
      for (py::ssize_t k = 0; k < k_count; ++k) s.habit(k, m) = habit(t, m, k);
    }
    if (log_pooled) {
      const auto pooled = log_pooled->unchecked<2>();
      s.pooled.resize(m_count);
      for (py::ssize_t m = 0; m < m_count; ++m) s.pooled[m] = pooled(t, m);
    }
    if (mahalanobis2) {
      const auto d2 = mahalanobis2->unchecked<2>();
      s.mahalanobis2.resize(m_count);
      for (py::ssize_t m = 0; m < m_count; ++m) s.mahalanobis2[m] = d2(t, m);
    }
    given.true_index.push_back(static_cast<int>(true_index.at(t)));
    given.operator_ids.push_back(static_cast<int>(operator_ids.at(t)));
    if (episode) given.episode_ids.push_back(episode->at(t));
    if (generator) {
      std::vector<int> slots(m_count);
      for (py::ssize_t m = 0; m < m_count; ++m) slots[m] = static_cast<int>(generator->at(t, m));
      given.generators.push_back(std::move(slots));
    }
  }
  given.generator_names = generator_names;
  given.state_dim = state_dim.value_or(0);
  studies::PosteriorMetricsOptions options;
  options.lambda = lam;
  options.feasible_probability = feasible_probability;
  options.intervals.resamples = bootstrap;
  options.intervals.level = interval_level;
  nlohmann::json report;
  {
    py::gil_scoped_release release;
    report = studies::PosteriorMetrics(given, options);
  }
  return ToPython(report);
}

}  // namespace

void BindScoring(py::module_& m) {
  m.def("_score", &Score, py::arg("data"), py::arg("dynamics"), py::arg("habits"), py::arg("pooled"),
        py::arg("sources"), py::arg("seeds"), py::kw_only(), py::arg("candidates"), py::arg("generators"),
        py::arg("trials"), py::arg("lam"), py::arg("precision"), py::arg("chunk"), py::arg("ambiguity_scale"),
        py::arg("other_operator_draws"), py::arg("map_lambda"), py::arg("map_prior_sigma"),
        py::arg("neighbour_tries"), py::arg("feasible_probability"), py::arg("solver_iterations"),
        py::arg("bootstrap"), py::arg("interval_level"), py::arg("quiet"));
  m.def("_posterior_metrics", &PosteriorMetrics, py::arg("log_physics"), py::arg("log_habit"), py::arg("true_index"),
        py::arg("operator"), py::arg("log_pooled"), py::arg("mahalanobis2"), py::arg("generator"),
        py::arg("generator_names"), py::arg("episode"), py::arg("lam"), py::arg("state_dim"),
        py::arg("feasible_probability"), py::arg("bootstrap"), py::arg("interval_level"));
}

}  // namespace hpn::python
