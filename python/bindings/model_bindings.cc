// The Python bindings of hpn's models: hpn.DynamicsModel (f) and hpn.HabitModel (g),
// loaded, saved, built from a model file's dict, evaluated on (N, D) rows, and trained
// with the options of `hpn train dynamics|habit` as keyword arguments.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "hpn/models/flows/flow_sampling.h"
#include "hpn/inference/model_concepts.h"
#include "hpn/internal/check.h"
#include "hpn/models/model_io.h"
#include "hpn/models/model_training.h"
#include "hpn/progress.h"
#include "hpn/split.h"
#include "py_support.h"

namespace hpn::python {

namespace {

// The record a model trained from Python carries (as the CLI's, with the dataset's path
// unknown: a dataset in memory).
nlohmann::json PythonRecord(const char* function, const models::TrainOptions& train, nlohmann::json config,
                            const Dataset& data) {
  return models::ModelRecord(std::string("python hpn.") + function, train.seed, std::move(config), "<memory>", data);
}

models::TrainOptions TrainingOptions(std::optional<uint64_t> seed, std::optional<int> epochs,
                                     std::optional<int> batch_size, std::optional<double> lr,
                                     std::optional<double> validation, std::optional<int> patience) {
  models::TrainOptions t;
  SetIfGiven(t.seed, seed);
  SetIfGiven(t.epochs, epochs);
  SetIfGiven(t.batch_size, batch_size);
  SetIfGiven(t.learning_rate, lr);
  SetIfGiven(t.validation_fraction, validation);
  SetIfGiven(t.patience, patience);
  t.Validate();
  return t;
}

// An epoch progress bar on stderr, as the CLI's (none when quiet).
PyDynamics TrainDynamics(const PyDataset& data, std::optional<std::string> model,
                         std::optional<std::vector<int>> hidden, std::optional<std::string> activation,
                         std::optional<double> hinge, std::optional<double> hinge_margin,
                         std::optional<int> exclude_operator, std::optional<uint64_t> seed, std::optional<int> epochs,
                         std::optional<int> batch_size, std::optional<double> lr, std::optional<double> validation,
                         std::optional<int> patience, std::optional<std::string> precision, bool quiet) {
  models::DynamicsSpec spec;
  if (model) spec.kind = models::ParseDynamicsKind(*model);
  SetIfGiven(spec.hidden, hidden);
  if (activation) spec.activation = models::ParseActivation(*activation);
  models::DynamicsTraining training;
  training.train = TrainingOptions(seed, epochs, batch_size, lr, validation, patience);
  SetIfGiven(training.hinge_beta, hinge);
  SetIfGiven(training.hinge_margin, hinge_margin);
  if (precision) training.train.precision = hpn::ParsePrecision(*precision);
  hpn::internal::CheckNonNegative("train_dynamics", "hinge", training.hinge_beta);
  Dataset d = data.dataset();
  if (exclude_operator) {
    const int k = *exclude_operator;
    if (k < 0 || k >= d.metadata.num_operators()) {
      throw std::invalid_argument("train_dynamics: exclude_operator " + std::to_string(k) +
                                  " is not an operator of the data (it has " +
                                  std::to_string(d.metadata.num_operators()) + ")");
    }
    d = Filter(d, [k](const Episode& e) { return e.operator_id != k; });
  }
  py::gil_scoped_release release;
  ProgressBar bar("train f", training.train.epochs, !quiet);
  training.train.progress = models::ProgressOverNetworks(&bar, 1);
  const models::DynamicsFit fit = models::FitDynamicsModel(d, spec, training);
  bar.Finish();
  training.train.progress = nullptr;
  nlohmann::json record = PythonRecord("train_dynamics", training.train, training.ToJson(), d);
  record["excluded_operator"] = exclude_operator.value_or(-1);
  record["summary"] = fit.summary.ToJson();
  record["validation_mse"] = fit.validation_mse;
  return {fit.model, std::move(record)};
}

PyHabits TrainHabit(const PyDataset& data, bool pooled, const std::string& density, std::optional<int> components,
                    std::optional<double> min_sigma, std::optional<int> flow_iterations,
                    std::optional<std::vector<int>> hidden,
                    std::optional<std::string> activation, std::optional<uint64_t> seed, std::optional<int> epochs,
                    std::optional<int> batch_size, std::optional<double> lr, std::optional<double> validation,
                    std::optional<int> patience, std::optional<std::string> precision, bool quiet) {
  models::HabitSpec spec;
  spec.pooled = pooled;
  spec.density = models::ParseHabitDensity(density);
  SetIfGiven(spec.components, components);
  SetIfGiven(spec.min_sigma, min_sigma);
  SetIfGiven(spec.hidden, hidden);
  if (activation) spec.activation = models::ParseActivation(*activation);
  models::HabitTraining training;
  training.train = TrainingOptions(seed, epochs, batch_size, lr, validation, patience);
  SetIfGiven(training.flow.iterations, flow_iterations);
  training.train.precision =
      models::HabitPrecision(spec, precision ? std::optional(hpn::ParsePrecision(*precision)) : std::nullopt);
  py::gil_scoped_release release;
  const int runs = pooled ? 1 : data.dataset().metadata.num_operators();
  ProgressBar bar("train g", static_cast<int64_t>(runs) * training.ProgressSteps(spec), !quiet);
  training.train.progress = models::ProgressOverNetworks(&bar, runs);
  const models::HabitFit fit = models::FitHabitModel(data.dataset(), spec, training);
  bar.Finish();
  training.train.progress = nullptr;
  nlohmann::json summaries = nlohmann::json::array();
  for (const models::TrainSummary& s : fit.summaries) summaries.push_back(s.ToJson());
  nlohmann::json record = PythonRecord("train_habit", training.train, training.ToJson(), data.dataset());
  record["summaries"] = summaries;
  return {fit.model, std::move(record)};
}

// A dynamics model's (states, actions, next_states) rows as columns, checked against
// its dimensions and each other; `what` names the method in errors.
struct Transitions {
  Eigen::MatrixXd z, a, zn;
};
Transitions DynamicsColumns(const PyDynamics& f, const char* what, const DoubleArray& states,
                            const DoubleArray& actions, const DoubleArray* next_states) {
  const std::string w = what;
  Transitions t;
  t.z = Columns(states, w + ": states", -1, f.model.state_dim());
  t.a = Columns(actions, w + ": actions", t.z.cols(), f.model.action_dim());
  if (next_states != nullptr) t.zn = Columns(*next_states, w + ": next_states", t.z.cols(), f.model.state_dim());
  return t;
}

// A habit model's (states, commands, actions) rows as columns, likewise.
struct Samples {
  Eigen::MatrixXd z, u, a;
};
Samples HabitColumns(const PyHabits& g, const char* what, const DoubleArray& states, const DoubleArray& commands,
                     const DoubleArray* actions) {
  const std::string w = what;
  Samples s;
  s.z = Columns(states, w + ": states", -1, g.model.state_dim());
  s.u = Columns(commands, w + ": commands", s.z.cols(), g.model.command_dim());
  if (actions != nullptr) s.a = Columns(*actions, w + ": actions", s.z.cols(), g.model.action_dim());
  return s;
}

// The operator argument of a habit model's methods: an int, or "any" for a pooled
// model's pooled prior.
int OperatorArgument(const py::object& op) {
  if (py::isinstance<py::str>(op)) {
    if (op.cast<std::string>() == "any") return models::HabitModel::kAnyOperator;
    throw std::invalid_argument("operator is '" + op.cast<std::string>() + "', but must be an int or 'any'");
  }
  if (!py::isinstance<py::int_>(op)) throw std::invalid_argument("operator must be an int or 'any'");
  return op.cast<int>();
}

}  // namespace

void BindModels(py::module_& m) {
  py::class_<PyDynamics>(m, "DynamicsModel",
                         "The dynamics model f: z' ~ N(f(z, a), diag(noise_sigma^2)). Arrays are (N, D), one row "
                         "per transition.")
      .def_static("load", [](const std::filesystem::path& path) {
            py::gil_scoped_release release;
            return PyDynamics{models::LoadDynamicsModel(path), models::LoadModelTraining(path)};
          }, py::arg("path"), "Reads a model file of hpn train dynamics (every check of hpn's loader).")
      .def_static("from_dict", [](const py::dict& d) {
            const nlohmann::json j = FromPython(d);
            return PyDynamics{models::DynamicsModelFromJson(j, "<dict>"), j.value("training", nlohmann::json::object())};
          }, py::arg("model"), "A model from a model file's content (as to_dict gives), with every check of load.")
      .def("to_dict", [](const PyDynamics& f) { return ToPython(models::DynamicsModelToJson(f.model, f.training)); },
           "The model file's content: architecture, parameters, normalisers, noise, training record.")
      .def("save", [](const PyDynamics& f, const std::filesystem::path& path) {
            py::gil_scoped_release release;
            models::SaveDynamicsModel(f.model, f.training, path);
          }, py::arg("path"), "Writes the model file (JSON), atomically.")
      .def_property_readonly("state_dim", [](const PyDynamics& f) { return f.model.state_dim(); })
      .def_property_readonly("action_dim", [](const PyDynamics& f) { return f.model.action_dim(); })
      .def_property_readonly("kind", [](const PyDynamics& f) { return std::string(models::ToString(f.model.spec().kind)); })
      .def_property_readonly("noise_sigma", [](const PyDynamics& f) { return Vector(f.model.noise().sigma()); })
      .def_property_readonly("training", [](const PyDynamics& f) { return ToPython(f.training); })
      .def("predict", [](const PyDynamics& f, const DoubleArray& states, const DoubleArray& actions) {
            const Transitions t = DynamicsColumns(f, "predict", states, actions, nullptr);
            py::gil_scoped_release release;
            const Eigen::MatrixXd next = f.model.PredictBatch(t.z, t.a);
            py::gil_scoped_acquire acquire;
            return Rows(next);
          }, py::arg("states"), py::arg("actions"), "f(z, a): (N, dim z)")
      .def("log_likelihood", [](const PyDynamics& f, const DoubleArray& states, const DoubleArray& actions,
                                const DoubleArray& next_states) {
            const auto [z, a, zn] = DynamicsColumns(f, "log_likelihood", states, actions, &next_states);
            py::gil_scoped_release release;
            const Eigen::VectorXd l = f.model.LogLikelihood(z, a, zn);
            py::gil_scoped_acquire acquire;
            return Vector(l);
          }, py::arg("states"), py::arg("actions"), py::arg("next_states"),
           "log N(z'; f(z, a), S_f) per row, constants kept: (N,)")
      .def("mahalanobis2", [](const PyDynamics& f, const DoubleArray& states, const DoubleArray& actions,
                              const DoubleArray& next_states) {
            const auto [z, a, zn] = DynamicsColumns(f, "mahalanobis2", states, actions, &next_states);
            py::gil_scoped_release release;
            const Eigen::VectorXd d2 = f.model.noise().Mahalanobis2Block(f.model.PredictBatch(z, a) - zn);
            py::gil_scoped_acquire acquire;
            return Vector(d2);
          }, py::arg("states"), py::arg("actions"), py::arg("next_states"),
           "|(f(z, a) - z') / noise_sigma|^2 per row: the statistic of the feasible set F (N,)")
      .def("fit_noise", [](const PyDynamics& f, const DoubleArray& states, const DoubleArray& actions,
                           const DoubleArray& next_states) {
            const auto [z, a, zn] = DynamicsColumns(f, "fit_noise", states, actions, &next_states);
            PyDynamics out = f;
            out.model.set_noise(densities::DiagonalGaussian::FitToResiduals(f.model.PredictBatch(z, a) - zn));
            return out;
          }, py::arg("states"), py::arg("actions"), py::arg("next_states"),
           "A copy with noise_sigma fitted on these (held-out) transitions, as hpn's training fits it: the RMS "
           "residual per dimension.")
      .def("__repr__", [](const PyDynamics& f) {
        return "<hpn.DynamicsModel " + std::string(models::ToString(f.model.spec().kind)) + ": state " +
               std::to_string(f.model.state_dim()) + ", action " + std::to_string(f.model.action_dim()) + ">";
      });

  py::class_<PyHabits>(m, "HabitModel",
                       "Per-operator (or pooled) habit models p(a | z, u, k): Gaussian, a ~ N(g_k(z, u), "
                       "diag(noise_sigma(k)^2)), a mixture of Gaussians (density 'mixture'; predict gives its mean) or a "
                       "conditional flow (density 'flow'; predict gives the image of the source's mode). "
                       "An operator is an int in 0..K-1, or 'any' for a pooled model's pooled prior.")
      .def_static("load", [](const std::filesystem::path& path) {
            py::gil_scoped_release release;
            return PyHabits{models::LoadHabitModel(path), models::LoadModelTraining(path)};
          }, py::arg("path"), "Reads a model file of hpn train habit (every check of hpn's loader).")
      .def_static("from_dict", [](const py::dict& d) {
            const nlohmann::json j = FromPython(d);
            return PyHabits{models::HabitModelFromJson(j, "<dict>"), j.value("training", nlohmann::json::object())};
          }, py::arg("model"), "A model from a model file's content (as to_dict gives), with every check of load.")
      .def("to_dict", [](const PyHabits& g) { return ToPython(models::HabitModelToJson(g.model, g.training)); })
      .def("save", [](const PyHabits& g, const std::filesystem::path& path) {
            py::gil_scoped_release release;
            models::SaveHabitModel(g.model, g.training, path);
          }, py::arg("path"), "Writes the model file (JSON), atomically.")
      .def_property_readonly("state_dim", [](const PyHabits& g) { return g.model.state_dim(); })
      .def_property_readonly("command_dim", [](const PyHabits& g) { return g.model.command_dim(); })
      .def_property_readonly("action_dim", [](const PyHabits& g) { return g.model.action_dim(); })
      .def_property_readonly("num_operators", [](const PyHabits& g) { return g.model.num_operators(); })
      .def_property_readonly("pooled", [](const PyHabits& g) { return g.model.pooled(); })
      .def_property_readonly("density", [](const PyHabits& g) { return std::string(models::ToString(g.model.density())); })
      .def_property_readonly("training", [](const PyHabits& g) { return ToPython(g.training); })
      .def("noise_sigma", [](const PyHabits& g, const py::object& op) { return Vector(g.model.noise(OperatorArgument(op)).sigma()); },
           py::arg("operator"))
      .def("predict", [](const PyHabits& g, const DoubleArray& states, const DoubleArray& commands, const py::object& op) {
            const int k = OperatorArgument(op);
            const Samples in = HabitColumns(g, "predict", states, commands, nullptr);
            py::gil_scoped_release release;
            const Eigen::MatrixXd a = g.model.PredictBatch(k, in.z, in.u);
            py::gil_scoped_acquire acquire;
            return Rows(a);
          }, py::arg("states"), py::arg("commands"), py::arg("operator"), "g_k(z, u): (N, dim a)")
      .def("log_likelihood", [](const PyHabits& g, const DoubleArray& states, const DoubleArray& commands,
                                const DoubleArray& actions, const py::object& op) -> py::array_t<double> {
            const auto [z, u, a] = HabitColumns(g, "log_likelihood", states, commands, &actions);
            if (!op.is_none()) {
              const int k = OperatorArgument(op);
              py::gil_scoped_release release;
              const Eigen::VectorXd l = g.model.LogLikelihood(k, z, u, a);
              py::gil_scoped_acquire acquire;
              return Vector(l);
            }
            // Every operator's: (N, K), the layout posterior_metrics takes per trial.
            Eigen::MatrixXd l(g.model.num_operators(), z.cols());
            {
              py::gil_scoped_release release;
              const inference::HabitsView view(g.model);
              for (int k = 0; k < g.model.num_operators(); ++k) l.row(k) = view.LogLikelihood(k, z, u, a).transpose();
            }
            return Rows(l);
          }, py::arg("states"), py::arg("commands"), py::arg("actions"), py::arg("operator") = py::none(),
           "log p(a | z, u, k) per row (the model's density), constants kept: (N,) for one operator, (N, K) for all (operator=None)")
      .def("fit_noise", [](const PyHabits& g, const DoubleArray& states, const DoubleArray& commands,
                           const DoubleArray& actions, const py::object& op) {
            const int k = OperatorArgument(op);
            const auto [z, u, a] = HabitColumns(g, "fit_noise", states, commands, &actions);
            PyHabits out = g;
            out.model.set_noise(k, models::HeldOutNoise(g.model, k, z, u, a));
            return out;
          }, py::arg("states"), py::arg("commands"), py::arg("actions"), py::arg("operator"),
           "A copy with operator k's noise_sigma fitted on these (held-out) samples, as hpn's training fits it.")
      .def("__repr__", [](const PyHabits& g) {
        return std::string("<hpn.HabitModel ") + (g.model.pooled() ? "pooled" : "per operator") + ": " +
               std::to_string(g.model.num_operators()) + " operators, state " + std::to_string(g.model.state_dim()) +
               ", command " + std::to_string(g.model.command_dim()) + ", action " + std::to_string(g.model.action_dim()) + ">";
      });

  py::class_<models::FlowModel>(m, "FlowModel",
                                "A flow model (hpn flow train): an OT-CFM / I-CFM velocity field integrated with "
                                "CVODE, for samples and exact log-densities. Conditional flows take one condition "
                                "row per sample.")
      .def_static("load", [](const std::filesystem::path& path) {
            py::gil_scoped_release release;
            return models::LoadFlowModel(path);
          }, py::arg("path"))
      .def_property_readonly("state_dim", [](const models::FlowModel& f) { return f.field.state_dim(); })
      .def_property_readonly("condition_dim", [](const models::FlowModel& f) { return f.field.condition_dim(); })
      .def("sample", [](const models::FlowModel& f, std::optional<int> count, std::optional<DoubleArray> conditions,
                        uint64_t seed, const std::string& method, std::optional<double> rtol,
                        std::optional<double> atol) {
            Eigen::MatrixXd c(0, count.value_or(0));
            if (f.field.condition_dim() > 0) {
              if (!conditions) throw std::invalid_argument("sample: a conditional flow needs conditions (N, dim c)");
              c = Columns(*conditions, "sample: conditions", -1, f.field.condition_dim());
            } else if (conditions) {
              throw std::invalid_argument("sample: an unconditional flow takes no conditions");
            } else if (!count || *count < 1) {
              throw std::invalid_argument("sample: give count >= 1 for an unconditional flow");
            }
            ode::OdeOptions ode = models::FlowDensityOptions{}.ode;  // hpn flow's tolerances
            ode.method = ode::ParseOdeMethod(method);
            SetIfGiven(ode.rtol, rtol);
            SetIfGiven(ode.atol, atol);
            ode.Validate();
            Eigen::MatrixXd samples;
            ode::OdeSummary summary;
            {
              py::gil_scoped_release release;
              std::mt19937_64 rng(seed);  // as hpn flow sample: the same seed, the same samples
              const Eigen::MatrixXd x0 = models::SampleSource(f, static_cast<int>(c.cols()), rng);
              summary = models::SampleFlow(f, x0, c, ode, &samples);
            }
            if (!summary.success) throw std::runtime_error("sample: the CVODE solve failed: " + summary.message);
            return Rows(samples);
          }, py::kw_only(), py::arg("count") = py::none(), py::arg("conditions") = py::none(), py::arg("seed") = 0,
           py::arg("method") = "adams", py::arg("rtol") = py::none(), py::arg("atol") = py::none(),
           "Samples (N, d) in the flow's own variables: count of them for an unconditional flow (as hpn flow "
           "sample, the same seed gives the same samples), one per condition row (N, dim c, data units) for a "
           "conditional one. A physics flow's variables are y = z' - z given c = [z, a]: add z for next states. "
           "rtol / atol default to hpn flow's (1e-5).")
      .def("logp", [](const models::FlowModel& f, const DoubleArray& points, std::optional<DoubleArray> conditions,
                      const std::string& method, std::optional<double> rtol, std::optional<double> atol,
                      const std::string& trace, uint64_t seed) {
            const Eigen::MatrixXd y = Columns(points, "logp: points", -1, f.field.state_dim());
            Eigen::MatrixXd c(0, y.cols());
            if (f.field.condition_dim() > 0) {
              if (!conditions) throw std::invalid_argument("logp: a conditional flow needs conditions (N, dim c)");
              c = Columns(*conditions, "logp: conditions", y.cols(), f.field.condition_dim());
            }
            models::FlowDensityOptions density;
            density.ode.method = ode::ParseOdeMethod(method);
            SetIfGiven(density.ode.rtol, rtol);
            SetIfGiven(density.ode.atol, atol);
            density.ode.Validate();
            density.trace = models::ParseTraceEstimator(trace);
            density.seed = seed;
            Eigen::VectorXd log_p;
            ode::OdeSummary summary;
            {
              py::gil_scoped_release release;
              summary = models::FlowLogDensity(f, y, c, density, &log_p);
            }
            if (!summary.success) throw std::runtime_error("logp: the CVODE density solve failed: " + summary.message);
            return Vector(log_p);
          }, py::arg("points"), py::kw_only(), py::arg("conditions") = py::none(), py::arg("method") = "adams",
           py::arg("rtol") = py::none(), py::arg("atol") = py::none(), py::arg("trace") = "exact", py::arg("seed") = 0,
           "Exact log-densities log p(y | c), (N,), in the flow's own variables (a physics flow: y = z' - z, "
           "c = [z, a]); trace exact, or hutchinson with probes from seed; rtol / atol default to hpn flow's.");

  // Options left None take hpn's defaults (those of hpn train's flags).
  const auto none = py::none();
  m.def("train_dynamics", &TrainDynamics, py::arg("data"), py::kw_only(), py::arg("model") = none,
        py::arg("hidden") = none, py::arg("activation") = none, py::arg("hinge") = none,
        py::arg("hinge_margin") = none, py::arg("exclude_operator") = none, py::arg("seed") = none,
        py::arg("epochs") = none, py::arg("batch_size") = none, py::arg("lr") = none, py::arg("validation") = none,
        py::arg("patience") = none, py::arg("precision") = none, py::arg("quiet") = false,
        "Trains f as hpn train dynamics does: the same options as keyword arguments (model linear|mlp|residual, "
        "hidden widths, activation, hinge, hinge_margin, exclude_operator, seed, epochs, batch_size, lr, "
        "validation, patience, precision float32|float64), the same defaults, the same model for the same seed; a progress bar on stderr "
        "unless quiet.");
  m.def("train_habit", &TrainHabit, py::arg("data"), py::kw_only(), py::arg("pooled") = false,
        py::arg("density") = "gaussian", py::arg("components") = none, py::arg("min_sigma") = none,
        py::arg("flow_iterations") = none,
        py::arg("hidden") = none, py::arg("activation") = none, py::arg("seed") = none, py::arg("epochs") = none,
        py::arg("batch_size") = none, py::arg("lr") = none, py::arg("validation") = none,
        py::arg("patience") = none, py::arg("precision") = none, py::arg("quiet") = false,
        "Trains per-operator (or pooled) habit models as hpn train habit does (same options and defaults; density "
        "gaussian|mixture|flow, components and min_sigma for a mixture, flow_iterations for a flow; precision "
        "float32|float64, float64 only for mixture and flow).");
}

}  // namespace hpn::python
