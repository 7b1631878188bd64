// hpn flow train | sample | logp: a flow model file from training, and its two uses.
#include <cstdio>
#include <memory>
#include <optional>

#include "flow_commands.h"
#include "flow_flags.h"
#include "points_csv.h"
#include "hpn/dataset_io.h"
#include "hpn/error.h"
#include "hpn/inference/flow_sampling.h"
#include "hpn/models/model_io.h"
#include "hpn/models/physics_flow.h"
#include "hpn/models/toy_distributions.h"
#include "hpn/progress.h"
#include "hpn/report.h"
#include "hpn/rng.h"
#include "hpn/version.h"
#include "options.h"

namespace hpn::cli {

namespace {

// The conditions a conditional flow asks of a table's transitions: its file's training
// record names them ("physics": [z; a], "entangled": [z; u]).
Eigen::MatrixXd ConditionsForFlow(const std::string& model_path, const TransitionTable& table) {
  return models::FlowConditionsOf(table, models::ParseFlowConditioning(models::LoadModelTraining(model_path).value(
                                             "conditioning", std::string("physics"))));
}

}  // namespace

int RunFlowTrain(const Args& args) {
  const std::string command = "flow train";
  std::string source, target, data_path, conditioning, hidden, out;
  models::PhysicsFlowOptions physics;
  po::options_description options("options");
  options.add_options()
      ("target", po::value(&target), "a 2-D toy target: moons, 8gaussians or standard_normal")
      ("source", po::value(&source)->default_value("8gaussians"), "the toy's source: standard_normal or 8gaussians")
      ("data", po::value(&data_path), "or: a dataset (.h5/.csv) for a flow of z' given (z, a) or (z, u)")
      ("conditioning", po::value(&conditioning)->default_value("physics"), "with --data: physics (z, a) or entangled (z, u)")
      ("hidden", po::value(&hidden), "hidden widths (toy default 64,64,64; data default 128,128)");
  FlowTrainingFlags().Add(options);
  options.add_options()
      ("checkpoint-every", po::value<int>()->default_value(0), "save the model every N iterations (0: at the end only)")
      ("out", po::value(&out)->required(), "model file to write (JSON)")
      ("quiet,q", "no progress bar");
  po::variables_map values;
  if (!ParseOptions(command, "(--target T | --data D) [options] --out MODEL", args, options, values)) return 0;
  if (values.count("target") == values.count("data")) throw UsageError{command, "give exactly one of --target and --data"};
  const bool quiet = values.count("quiet") > 0;
  models::FlowMatchingOptions training = physics.training;
  std::optional<models::FlowModel> flow;
  std::optional<models::TransitionFlowData> transitions;
  std::optional<TransitionTable> table;
  std::optional<models::ToyFlowData> toy_data;
  nlohmann::json config;
  try {
    if (values.count("target")) {
      training = FlowTrainingFlags::Apply(command, values, models::FlowMatchingOptions{});
      const std::vector<int> widths = values.count("hidden") ? ParseWidths(command, "hidden", hidden) : std::vector<int>{64, 64, 64};
      std::mt19937_64 init_rng(DeriveSeed(training.seed, 1));
      flow = models::MakeFlowModel({2, 0, widths, models::Activation::kSelu}, models::ParseToyDistribution(source), init_rng);
      toy_data.emplace(models::ParseToyDistribution(source), models::ParseToyDistribution(target));
      config = {{"source", source}, {"target", target}, {"hidden", widths}};
    } else {
      training = FlowTrainingFlags::Apply(command, values, physics.training);
      physics.conditioning = models::ParseFlowConditioning(conditioning);
      if (values.count("hidden")) physics.hidden = ParseWidths(command, "hidden", hidden);
      table = ReadDataset(data_path).Flatten();
      physics.training = training;
      flow = MakePhysicsFlow(*table, physics);
      transitions.emplace(*table, *flow, physics.conditioning);
      config = physics.ToJson();
      config["data"] = data_path;
    }
  } catch (const std::invalid_argument& e) {
    throw UsageError{command, e.what()};
  }
  config["training"] = training.ToJson();
  config["hpn_version"] = HPN_VERSION_STRING;
  ProgressBar bar("flow train", training.iterations, !quiet);
  training.progress = [&bar](int it, int, double loss) { bar.Update(it, "loss " + std::to_string(loss)); };
  training.checkpoint_every = values["checkpoint-every"].as<int>();
  training.checkpoint = [&](int iteration) {
    nlohmann::json checkpoint = config;
    checkpoint["checkpoint_iteration"] = iteration;
    models::SaveFlowModel(*flow, checkpoint, out);
  };
  models::FlowMatchingData& data = toy_data ? *toy_data : static_cast<models::FlowMatchingData&>(*transitions);
  const models::FlowMatchingSummary summary = models::TrainFlowMatching(&flow->field, data, training);
  bar.Finish();
  config["summary"] = summary.ToJson();
  models::SaveFlowModel(*flow, config, out);
  if (!quiet) {
    std::printf("trained %d iterations (%.0f/s), final loss %.5f; wrote %s\n", summary.iterations,
                summary.iterations_per_second, summary.final_loss, out.c_str());
  }
  return 0;
}

int RunFlowSample(const Args& args) {
  const std::string command = "flow sample";
  std::string model_path, data_path, out, method;
  int count = 2000;
  uint64_t seed = 0;
  inference::OdeOptions ode{inference::OdeMethod::kAdams, 1e-5, 1e-5};
  po::options_description options("options");
  options.add_options()
      ("model", po::value(&model_path)->required(), "flow model (hpn flow train)")
      ("count", po::value(&count)->default_value(count), "particles (unconditional flows)")
      ("data", po::value(&data_path), "conditional flows: one sample of z' per transition of this dataset")
      ("method", po::value(&method)->default_value("adams"), "CVODE method: adams or bdf (matrix-free GMRES)")
      ("rtol", po::value(&ode.rtol)->default_value(ode.rtol), "relative tolerance")
      ("atol", po::value(&ode.atol)->default_value(ode.atol), "absolute tolerance")
      ("seed", po::value(&seed)->default_value(seed), "seed of the source draws")
      ("out", po::value(&out)->required(), "samples to write (CSV)")
      ("quiet,q", "no summary line");
  po::variables_map values;
  if (!ParseOptions(command, "--model M [--count N | --data D] [options] --out CSV", args, options, values)) return 0;
  try {
    ode.method = inference::ParseOdeMethod(method);
    ode.Validate();
  } catch (const std::exception& e) {
    throw UsageError{command, e.what()};
  }
  const models::FlowModel flow = models::LoadFlowModel(model_path);
  Eigen::MatrixXd conditions(0, count);
  std::optional<TransitionTable> table;
  if (flow.field.condition_dim() > 0) {
    if (!values.count("data")) throw UsageError{command, "a conditional flow needs --data for its conditions"};
    table = ReadDataset(data_path).Flatten();
    conditions = ConditionsForFlow(model_path, *table);
    count = static_cast<int>(table->size());
  }
  std::mt19937_64 rng(seed);
  const Eigen::MatrixXd x0 = models::SampleSource(flow, count, rng);
  Eigen::MatrixXd samples;
  const inference::OdeSummary summary = inference::SampleFlow(flow, x0, conditions, ode, &samples);
  if (!summary.success) throw std::runtime_error("sampling failed: " + summary.message);
  if (table) samples += table->states;  // the flow's points are state changes
  std::string header;
  for (int r = 0; r < samples.rows(); ++r) header += (r ? ",x" : "x") + std::to_string(r);
  WritePointsCsv(out, header, {{"", &samples}});
  if (!values.count("quiet")) {
    std::printf("sampled %d points: %ld steps, NFE %ld; wrote %s\n", count, summary.steps, summary.rhs_evaluations,
                out.c_str());
  }
  return 0;
}

int RunFlowLogp(const Args& args) {
  const std::string command = "flow logp";
  std::string model_path, data_path, points_path, out, method, trace;
  inference::FlowDensityOptions density;
  po::options_description options("options");
  options.add_options()
      ("model", po::value(&model_path)->required(), "flow model (hpn flow train)")
      ("points", po::value(&points_path), "unconditional flows: points to score (CSV with a header row)")
      ("data", po::value(&data_path), "conditional flows: log p(z' | c) of every transition of this dataset")
      ("method", po::value(&method)->default_value("adams"), "CVODE method: adams or bdf")
      ("rtol", po::value(&density.ode.rtol)->default_value(density.ode.rtol), "relative tolerance")
      ("atol", po::value(&density.ode.atol)->default_value(density.ode.atol), "absolute tolerance")
      ("trace", po::value(&trace)->default_value("exact"), "exact or hutchinson")
      ("seed", po::value(&density.seed)->default_value(density.seed), "seed of Hutchinson's probes")
      ("out", po::value(&out)->required(), "log-densities to write (CSV)")
      ("quiet,q", "no summary line");
  po::variables_map values;
  if (!ParseOptions(command, "--model M (--points CSV | --data D) [options] --out CSV", args, options, values)) {
    return 0;
  }
  try {
    density.ode.method = inference::ParseOdeMethod(method);
    density.trace = inference::ParseTraceEstimator(trace);
    density.ode.Validate();
  } catch (const std::exception& e) {
    throw UsageError{command, e.what()};
  }
  const models::FlowModel flow = models::LoadFlowModel(model_path);
  Eigen::MatrixXd y, c;
  if (flow.field.condition_dim() > 0) {
    if (!values.count("data")) throw UsageError{command, "a conditional flow needs --data"};
    const TransitionTable table = ReadDataset(data_path).Flatten();
    y = table.next_states - table.states;
    c = ConditionsForFlow(model_path, table);
  } else {
    if (!values.count("points")) throw UsageError{command, "an unconditional flow needs --points"};
    y = ReadPointsCsv(points_path, flow.field.state_dim());
    c.resize(0, y.cols());
  }
  Eigen::VectorXd log_p;
  const inference::OdeSummary summary = inference::FlowLogDensity(flow, y, c, density, &log_p);
  if (!summary.success) throw std::runtime_error("the density solve failed: " + summary.message);
  const Eigen::MatrixXd rows = log_p.transpose();
  WritePointsCsv(out, "log_p", {{"", &rows}});
  if (!values.count("quiet")) {
    std::printf("log p of %ld points: mean %.4f; %ld steps, NFE %ld; wrote %s\n", static_cast<long>(log_p.size()),
                log_p.mean(), summary.steps, summary.rhs_evaluations, out.c_str());
  }
  return 0;
}

}  // namespace hpn::cli
