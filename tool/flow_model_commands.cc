// hpn flow train | sample | logp: a flow model file from training, and its two uses.
#include <cstdio>
#include <memory>
#include <optional>

#include "flow_commands.h"
#include "flow_flags.h"
#include "hpn/points_csv.h"
#include "hpn/job_ranks.h"
#include "hpn/dataset_io.h"
#include "hpn/error.h"
#include "hpn/models/flows/flow_sampling.h"
#include "hpn/models/model_io.h"
#include "hpn/models/flows/physics_flow.h"
#include "hpn/models/flows/toy_distributions.h"
#include "hpn/progress.h"
#include "hpn/report.h"
#include "hpn/rng.h"
#include "hpn/version.h"
#include "model_flags.h"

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
  std::string source = "8gaussians", target, data_path, conditioning = "physics", hidden, out;
  int checkpoint_every = 0;
  uint64_t seed = 0;
  models::PhysicsFlowOptions physics;
  FlowTrainingFlags training_flags;
  Flags flags("flow train", "(--target T | --data D) [options] --out MODEL");
  flags.Optional("target", &target, "a 2-D toy target: moons, 8gaussians or standard_normal")
      .Add("source", &source, "the toy's source: standard_normal or 8gaussians")
      .Optional("data", &data_path, "or: a dataset (.h5/.csv) for a flow of z' given (z, a) or (z, u)")
      .Add("conditioning", &conditioning, "with --data: physics (z, a) or entangled (z, u)")
      .Optional("hidden", &hidden, "hidden widths (toy default 64,64,64; data default 128,128)");
  training_flags.Add(flags);
  flags.Add("seed", &seed, "seed of the weights and the draws")
      .Add("checkpoint-every", &checkpoint_every, "save the model every N iterations (0: at the end only)")
      .Required("out", &out, "model file to write (JSON)")
      .Switch("quiet,q", "no progress bar");
  if (!flags.Parse(args)) return 0;
  if (flags.Given("target") == flags.Given("data")) flags.Fail("give exactly one of --target and --data");
  if (checkpoint_every < 0) flags.Fail("--checkpoint-every is " + std::to_string(checkpoint_every) + ", but must be non-negative");
  flags.CheckOutput("out", out);
  const bool quiet = flags.Given("quiet");
  models::FlowMatchingOptions training;
  std::optional<models::FlowModel> flow;
  std::optional<models::SampleFlowData> transitions;
  std::optional<TransitionTable> table;
  std::optional<models::ToyFlowData> toy_data;
  nlohmann::json config;
  if (flags.Given("target")) {
    training = training_flags.Apply(flags, models::FlowMatchingOptions{});
    training.seed = seed;
    const std::vector<int> widths = flags.Given("hidden") ? ParseWidths(flags, "hidden", hidden) : std::vector<int>{64, 64, 64};
    std::mt19937_64 init_rng(DeriveSeed(training.seed, 1));
    const models::ToyDistribution from = flags.CheckFlag("source", [&] { return models::ParseToyDistribution(source); });
    const models::ToyDistribution to = flags.CheckFlag("target", [&] { return models::ParseToyDistribution(target); });
    flow = models::MakeFlowModel({2, 0, widths, models::Activation::kSelu}, from, init_rng);
    toy_data.emplace(from, to);
    config = {{"source", source}, {"target", target}, {"hidden", widths}};
  } else {
    training = training_flags.Apply(flags, physics.training);
    training.seed = seed;
    flags.Check([&] { physics.conditioning = models::ParseFlowConditioning(conditioning); });
    if (flags.Given("hidden")) physics.hidden = ParseWidths(flags, "hidden", hidden);
    table = ReadDatasetFlag(flags, "data", data_path).Flatten();
    physics.training = training;
    flow = MakePhysicsFlow(*table, physics);
    transitions.emplace(*table, *flow, physics.conditioning);
    config = physics.ToJson();
    config["data"] = data_path;
  }
  training.ranks = &CurrentRanks();  // under hpn-mpi: rank 0 plans, every rank steps on its share
  config["training"] = training.ToJson();
  config["hpn_version"] = HPN_VERSION_STRING;
  ProgressBar bar("flow train", training.iterations, !quiet);
  training.progress = [&bar](int it, int, double loss) { bar.Update(it, "loss " + std::to_string(loss)); };
  training.checkpoint_every = checkpoint_every;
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
    std::fprintf(Flags::SummaryStream(out), "trained %d iterations (%.0f/s), final loss %.5f; wrote %s\n", summary.iterations,
                summary.iterations_per_second, summary.final_loss, out.c_str());
  }
  return 0;
}

int RunFlowSample(const Args& args) {
  std::string model_path, data_path, out, method = "adams";
  int count = 2000;
  uint64_t seed = 0;
  ode::OdeOptions ode{ode::OdeMethod::kAdams, 1e-5, 1e-5};
  Flags flags("flow sample", "--model M [--count N | --data D] [options] --out CSV");
  flags.Required("model", &model_path, "flow model (hpn flow train)")
      .Add("count", &count, "particles (unconditional flows)")
      .Optional("data", &data_path, "conditional flows: one sample of z' per transition of this dataset")
      .Add("method", &method, "CVODE method: adams or bdf (matrix-free GMRES)")
      .Add("rtol", &ode.rtol, "relative tolerance")
      .Add("atol", &ode.atol, "absolute tolerance")
      .Add("seed", &seed, "seed of the source draws")
      .Required("out", &out, "samples to write (CSV; - for standard output)")
      .Switch("quiet,q", "no summary line");
  if (!flags.Parse(args)) return 0;
  flags.Check([&] {
    ode.method = ode::ParseOdeMethod(method);
    ode.Validate();
    hpn::internal::CheckPositive("flow sample", "count", count);
  });
  flags.CheckOutput("out", out);
  const models::FlowModel flow = LoadFlowFlag(flags, "model", model_path);
  if (flow.field.condition_dim() == 0 && flags.Given("data")) {
    flags.Fail("--data does not apply to an unconditional flow (its samples take no conditions)");
  }
  Eigen::MatrixXd conditions(0, count);
  std::optional<TransitionTable> table;
  if (flow.field.condition_dim() > 0) {
    if (!flags.Given("data")) flags.Fail("--model is a conditional flow: give --data for its conditions");
    if (!flags.Defaulted("count")) flags.Fail("--count does not apply to a conditional flow (one sample per transition of --data)");
    table = ReadDatasetFlag(flags, "data", data_path).Flatten();
    conditions = ConditionsForFlow(model_path, *table);
    count = static_cast<int>(table->size());
  }
  std::mt19937_64 rng(seed);
  const Eigen::MatrixXd x0 = models::SampleSource(flow, count, rng);
  Eigen::MatrixXd samples;
  const ode::OdeSummary summary = models::SampleFlow(flow, x0, conditions, ode, &samples);
  if (!summary.success) throw std::runtime_error("sampling failed: " + summary.message);
  if (table) samples += table->states;  // the flow's points are state changes
  std::string header;
  for (int r = 0; r < samples.rows(); ++r) header += (r ? ",x" : "x") + std::to_string(r);
  WritePointsCsv(out, header, {{"", &samples}});
  if (!flags.Given("quiet")) {
    std::fprintf(Flags::SummaryStream(out), "sampled %d points: %ld steps, NFE %ld; wrote %s\n", count, summary.steps,
                 summary.rhs_evaluations, out.c_str());
  }
  return 0;
}

int RunFlowLogp(const Args& args) {
  std::string model_path, data_path, points_path, out, method = "adams", trace = "exact";
  models::FlowDensityOptions density;
  Flags flags("flow logp", "--model M (--points CSV | --data D) [options] --out CSV");
  flags.Required("model", &model_path, "flow model (hpn flow train)")
      .Optional("points", &points_path, "unconditional flows: points to score (CSV with a header row)")
      .Optional("data", &data_path, "conditional flows: log p(z' | c) of every transition of this dataset")
      .Add("method", &method, "CVODE method: adams or bdf")
      .Add("rtol", &density.ode.rtol, "relative tolerance")
      .Add("atol", &density.ode.atol, "absolute tolerance")
      .Add("trace", &trace, "exact or hutchinson")
      .Add("seed", &density.seed, "seed of Hutchinson's probes")
      .Required("out", &out, "log-densities to write (CSV; - for standard output)")
      .Switch("quiet,q", "no summary line");
  if (!flags.Parse(args)) return 0;
  flags.Check([&] {
    density.ode.method = ode::ParseOdeMethod(method);
    density.trace = models::ParseTraceEstimator(trace);
    density.ode.Validate();
  });
  flags.CheckOutput("out", out);
  const models::FlowModel flow = LoadFlowFlag(flags, "model", model_path);
  Eigen::MatrixXd y, c;
  if (flow.field.condition_dim() > 0) {
    if (!flags.Given("data")) flags.Fail("--model is a conditional flow: give --data");
    if (flags.Given("points")) flags.Fail("--points does not apply to a conditional flow (use --data)");
    const TransitionTable table = ReadDatasetFlag(flags, "data", data_path).Flatten();
    y = table.next_states - table.states;
    c = ConditionsForFlow(model_path, table);
  } else {
    if (!flags.Given("points")) flags.Fail("--model is an unconditional flow: give --points");
    if (flags.Given("data")) flags.Fail("--data does not apply to an unconditional flow (use --points)");
    y = ReadPointsCsv(points_path, flow.field.state_dim());
    c.resize(0, y.cols());
  }
  Eigen::VectorXd log_p;
  const ode::OdeSummary summary = models::FlowLogDensity(flow, y, c, density, &log_p);
  if (!summary.success) throw std::runtime_error("the density solve failed: " + summary.message);
  const Eigen::MatrixXd rows = log_p.transpose();
  WritePointsCsv(out, "log_p", {{"", &rows}});
  if (!flags.Given("quiet")) {
    std::fprintf(Flags::SummaryStream(out), "log p of %ld points: mean %.4f; %ld steps, NFE %ld; wrote %s\n",
                 static_cast<long>(log_p.size()), log_p.mean(), summary.steps, summary.rhs_evaluations, out.c_str());
  }
  return 0;
}

}  // namespace hpn::cli
