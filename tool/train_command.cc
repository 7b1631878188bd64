// hpn train dynamics|habit|state-prior --data D ... --seed S --out FILE
#include <cstdio>
#include <vector>

#include "commands.h"
#include "flags.h"
#include "hpn/internal/check.h"
#include "hpn/job_ranks.h"
#include "hpn/models/model_io.h"
#include "hpn/models/model_training.h"
#include "hpn/progress.h"
#include "hpn/split.h"
#include "model_flags.h"
#include "training_flags.h"

namespace hpn::cli {

namespace {

int TrainDynamics(const Args& args) {
  std::string data_path, out, kind = "residual", hidden = "256,256", activation = "tanh", max_memory = "256M";
  int exclude = -1;
  models::DynamicsTraining training;
  Flags flags("train dynamics", "--data D --model KIND --seed S --out F [options]");
  flags.Required("data", &data_path, "dataset (.h5 or .csv)")
      .Add("model", &kind, "linear, mlp or residual", "dynamics model")
      .Add("hidden", &hidden, "hidden widths")
      .Add("activation", &activation, "tanh, relu, silu or selu")
      .Add("hinge", &training.hinge_beta, "wrong-action hinge strength beta (0 = off)", "hinge_beta")
      .Add("hinge-margin", &training.hinge_margin, "hinge margin in standardised squared error")
      .Optional("exclude-operator", &exclude, "train without this operator's episodes")
      .Required("out", &out, "model file to write (JSON)");
  AddTrainingFlags(flags, &training.train);
  std::string precision(hpn::ToString(training.train.precision));
  AddPrecisionFlag(flags, &precision, &training.train);
  AddMaxMemoryFlag(flags, &max_memory);
  if (!flags.Parse(args)) return 0;
  const bool quiet = flags.Given("quiet");
  models::DynamicsSpec spec;
  spec.hidden = ParseWidths(flags, "hidden", hidden);
  training.train.precision = PrecisionFlag(flags, precision);
  flags.Check([&] {
    spec.kind = models::ParseDynamicsKind(kind);
    spec.activation = models::ParseActivation(activation);
    training.train.Validate();
    hpn::internal::CheckNonNegative("train dynamics", "hinge_beta", training.hinge_beta);
  });
  flags.CheckOutput("out", out);

  const int64_t chunk_bytes = MaxMemoryFlag(flags, max_memory);
  const std::unique_ptr<EpisodeStream> stream = OpenStreamFlag(flags, "data", data_path);
  const DatasetMetadata metadata = stream->metadata();
  if (flags.Given("exclude-operator") && (exclude < 0 || exclude >= metadata.num_operators())) {
    flags.Fail("--exclude-operator " + std::to_string(exclude) + " is not an operator of --data (it has " +
               std::to_string(metadata.num_operators()) + ")");
  }
  TransitionTable transitions = ReadTransitionTable(*stream, chunk_bytes);
  if (flags.Given("exclude-operator")) {
    std::vector<int64_t> kept;
    for (int64_t i = 0; i < transitions.size(); ++i) {
      if (transitions.operator_ids[i] != exclude) kept.push_back(i);
    }
    transitions = transitions.Select(kept);
  }
  const nlohmann::json data_record = models::TrainingDataRecord(data_path, metadata, transitions);
  training.train.ranks = &CurrentRanks();  // under hpn-mpi each rank takes a share of every minibatch
  ProgressBar bar("train f", training.train.epochs, !quiet);
  training.train.progress = EpochProgress(&bar);
  const models::DynamicsFit fit = models::FitDynamicsModel(std::move(transitions), metadata, spec, training);
  bar.Finish();
  training.train.progress = nullptr;

  nlohmann::json record = models::ModelRecord("train dynamics", training.train.seed, training.ToJson(), data_record);
  record["excluded_operator"] = flags.Given("exclude-operator") ? exclude : -1;
  record["summary"] = fit.summary.ToJson();
  record["validation_mse"] = fit.validation_mse;
  models::SaveDynamicsModel(fit.model, record, out);
  if (!quiet) {
    std::fprintf(Flags::SummaryStream(out), "trained %s f on %lld transitions in %d epochs (%.1f s): validation MSE %.4g; wrote %s\n",
                models::ToString(spec.kind), static_cast<long long>(fit.num_train), fit.summary.epochs_run,
                fit.summary.seconds, fit.validation_mse, out.c_str());
  }
  return 0;
}

int TrainHabit(const Args& args) {
  std::string data_path, out, hidden = "64,64", activation = "tanh", density = "gaussian";
  models::HabitTraining training;
  models::HabitSpec spec;
  Flags flags("train habit", "--data D [--pooled] [--density gaussian|mixture|flow] --seed S --out F [options]");
  flags.Required("data", &data_path, "dataset (.h5 or .csv)")
      .Switch("pooled", "one network for all operators, with an operator embedding")
      .Add("density", &density,
           "the habit's density p(a | z, u, k): gaussian (one mode), mixture (C modes) or flow (a conditional flow)")
      .Add("components", &spec.components, "mixture: number of Gaussian components C")
      .Add("min-sigma", &spec.min_sigma, "mixture: each component's scale floor, in standard deviations of the actions")
      .Add("flow-iterations", &training.flow.iterations, "flow: flow-matching iterations per operator")
      .Add("flow-sigma", &training.flow.sigma, "flow: the probability path's width, in the actions' standard deviations")
      .Add("flow-tolerance", &spec.flow_tolerance, "flow: CVODE's rtol = atol when its log-density is solved")
      .Add("hidden", &hidden, "hidden widths")
      .Add("activation", &activation, "tanh, relu, silu or selu")
      .Required("out", &out, "model file to write (JSON)");
  AddTrainingFlags(flags, &training.train);
  std::string precision(hpn::ToString(training.train.precision));
  AddPrecisionFlag(flags, &precision, &training.train);
  if (!flags.Parse(args)) return 0;
  const bool quiet = flags.Given("quiet");
  spec.pooled = flags.Given("pooled");
  spec.hidden = ParseWidths(flags, "hidden", hidden);
  flags.CheckFlag("density", [&] { spec.density = models::ParseHabitDensity(density); });
  const hpn::Precision asked = PrecisionFlag(flags, precision);
  training.train.precision = flags.Check([&] {
    return models::HabitPrecision(spec, flags.Defaulted("precision") ? std::nullopt : std::optional(asked));
  });
  // Each density's own flags, refused where they would be ignored.
  for (const char* flag : {"components", "min-sigma"}) {
    if (flags.Given(flag) && !flags.Defaulted(flag) && spec.density != models::HabitDensity::kMixture) {
      flags.Fail(std::string("--") + flag + " applies to --density mixture only");
    }
  }
  for (const char* flag : {"flow-iterations", "flow-sigma", "flow-tolerance"}) {
    if (flags.Given(flag) && !flags.Defaulted(flag) && spec.density != models::HabitDensity::kFlow) {
      flags.Fail(std::string("--") + flag + " applies to --density flow only");
    }
  }
  flags.CheckFlag("components", [&] { hpn::internal::CheckPositive("train habit", "components", spec.components); });
  flags.CheckFlag("min-sigma", [&] { hpn::internal::CheckPositive("train habit", "min_sigma", spec.min_sigma); });
  flags.CheckFlag("flow-tolerance",
                  [&] { hpn::internal::CheckInRange("train habit", "flow_tolerance", spec.flow_tolerance, 1e-14, 0.5); });
  flags.Check([&] {
    spec.activation = models::ParseActivation(activation);
    training.train.Validate();
  });
  flags.CheckFlag("flow-iterations",
                  [&] { hpn::internal::CheckPositive("train habit", "iterations", training.flow.iterations); });
  flags.CheckFlag("flow-sigma", [&] { hpn::internal::CheckPositive("train habit", "sigma", training.flow.sigma); });
  flags.CheckOutput("out", out);

  const Dataset data = ReadDatasetFlag(flags, "data", data_path);
  const int runs = spec.pooled ? 1 : data.metadata.num_operators();
  training.train.ranks = &CurrentRanks();
  ProgressBar bar("train g", static_cast<int64_t>(runs) * training.ProgressSteps(spec), !quiet);
  training.train.progress = models::ProgressOverNetworks(&bar, runs);
  const models::HabitFit fit = models::FitHabitModel(data, spec, training);
  bar.Finish();
  training.train.progress = nullptr;

  nlohmann::json summaries = nlohmann::json::array();
  for (const auto& s : fit.summaries) summaries.push_back(s.ToJson());
  nlohmann::json record = ModelRecord("train habit", training.train.seed, training.ToJson(), data_path, data);
  record["summaries"] = summaries;
  models::SaveHabitModel(fit.model, record, out);
  if (!quiet) {
    std::fprintf(Flags::SummaryStream(out), "trained %s %s habit model%s for %d operators; wrote %s\n",
                 spec.pooled ? "a pooled" : "a per-operator", models::ToString(spec.density), spec.pooled ? "" : "s",
                 data.metadata.num_operators(), out.c_str());
  }
  return 0;
}

// The state prior p(z): a mixture over the corpus' states, by expectation maximisation.
int TrainStatePrior(const Args& args) {
  std::string data_path, out;
  models::StateDensityOptions options;
  Flags flags("train state-prior", "--data D [--components C] --seed S --out F");
  flags.Required("data", &data_path, "dataset (.h5 or .csv) whose states the prior describes")
      .Add("components", &options.components, "number of Gaussian components")
      .Add("min-sigma", &options.min_sigma, "each component's scale floor, in standard deviations of the states")
      .Add("iterations", &options.max_iterations, "at most this many EM iterations", "max_iterations")
      .Add("seed", &options.seed, "seed of the k-means++ initial means")
      .Switch("quiet,q", "print nothing on success")
      .Required("out", &out, "model file to write (JSON)");
  if (!flags.Parse(args)) return 0;
  flags.Check([&] { options.Validate(); });
  flags.CheckOutput("out", out);
  const Dataset data = ReadDatasetFlag(flags, "data", data_path);
  const models::StateDensityFit fit = models::FitStateDensity(data.Flatten().states, options);
  nlohmann::json record = ModelRecord("train state-prior", options.seed, options.ToJson(), data_path, data);
  record["iterations"] = fit.iterations;
  record["converged"] = fit.converged;
  record["mean_log_likelihood"] = fit.mean_log_likelihood;
  models::SaveStateDensity(fit.density, record, out);
  if (!flags.Given("quiet")) {
    std::fprintf(Flags::SummaryStream(out), "fitted a %d-component state prior in %d EM iterations%s: %.4g nats per state; wrote %s\n",
                 options.components, fit.iterations, fit.converged ? "" : " (not converged)", fit.mean_log_likelihood,
                 out.c_str());
  }
  return 0;
}

}  // namespace

int RunTrain(const Args& args) {
  static const std::vector<Subcommand> models = {
      {"dynamics", TrainDynamics, "the dynamics f (residual MLP by default) with its noise model"},
      {"habit", TrainHabit, "per-operator or pooled habit models g: gaussian, mixture or flow densities"},
      {"state-prior", TrainStatePrior, "a state prior p(z): a mixture over the training states by EM"},
  };
  return RunSubcommand("train", models, args, "model");
}

}  // namespace hpn::cli
