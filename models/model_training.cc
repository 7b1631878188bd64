#include "hpn/models/model_training.h"

#include <cstdio>
#include <limits>
#include <mutex>
#include <set>
#include <variant>
#include <vector>

#include <tbb/parallel_for.h>

#include "hpn/internal/check.h"
#include "hpn/models/networks/mixture_objective.h"
#include "hpn/models/flows/physics_flow.h"
#include "hpn/rng.h"
#include "hpn/split.h"

namespace hpn::models {

nlohmann::json DynamicsTraining::ToJson() const {
  nlohmann::json j = train.ToJson();
  j["hinge_beta"] = hinge_beta;
  j["hinge_margin"] = hinge_margin;
  return j;
}

FlowMatchingOptions HabitTraining::DefaultFlowTraining() {
  FlowMatchingOptions o = PhysicsFlowOptions::DefaultTraining();  // icfm, as every conditional flow
  o.sigma = 0.05;      // actions are noisier than the physics' state changes
  o.iterations = 3000;
  return o;
}

nlohmann::json HabitTraining::ToJson() const {
  nlohmann::json j = train.ToJson();
  // What each density trains in: only the Gaussian's regression fit has a float32 path.
  j["precision"] = {{"gaussian", ToString(train.precision)},
                    {"mixture", ToString(Precision::kFloat64)},
                    {"flow", ToString(Precision::kFloat64)}};
  j["any_operator_fraction"] = any_operator_fraction;
  j["flow"] = flow.ToJson();
  return j;
}

namespace {

struct TrainValidation {
  TransitionTable train;
  TransitionTable validation;  // empty when validation_fraction is 0
};

// A table's transitions split by episode id (Split's draw, on the ids in ascending order),
// the validation episodes' columns and the training ones', each in table order.
TrainValidation SplitTransitionsByEpisode(TransitionTable transitions, const TrainOptions& options) {
  const std::set<int64_t> ids(transitions.episode_ids.begin(), transitions.episode_ids.end());
  if (options.validation_fraction <= 0.0 || ids.size() < 2) return {std::move(transitions), {}};
  const std::vector<int64_t> held = DrawTestGroups({ids.begin(), ids.end()}, options.validation_fraction, options.seed);
  const std::set<int64_t> validation_ids(held.begin(), held.end());
  std::vector<int64_t> train_columns, validation_columns;
  for (int64_t i = 0; i < transitions.size(); ++i) {
    (validation_ids.contains(transitions.episode_ids[i]) ? validation_columns : train_columns).push_back(i);
  }
  return {transitions.Select(train_columns), transitions.Select(validation_columns)};
}

TrainValidation SplitEpisodes(const Dataset& data, const TrainOptions& options) {
  return SplitTransitionsByEpisode(data.Flatten(), options);
}

// Each operator contributes its own share of validation episodes, so every operator's
// noise scale is fitted on held-out data of that operator.
TrainValidation SplitEpisodesPerOperator(const Dataset& data, const TrainOptions& options) {
  Dataset train, validation;
  train.metadata = validation.metadata = data.metadata;
  for (int k = 0; k < data.metadata.num_operators(); ++k) {
    const Dataset only = Filter(data, [k](const Episode& e) { return e.operator_id == k; });
    if (only.episodes.empty()) continue;
    if (options.validation_fraction <= 0.0 || only.episodes.size() < 2) {
      train.episodes.insert(train.episodes.end(), only.episodes.begin(), only.episodes.end());
      continue;
    }
    const DatasetSplit split = Split(only, SplitAxis::kEpisode, options.validation_fraction,
                                     DeriveSeed(options.seed, 200 + k));
    train.episodes.insert(train.episodes.end(), split.train.episodes.begin(),
                          split.train.episodes.end());
    validation.episodes.insert(validation.episodes.end(), split.test.episodes.begin(),
                               split.test.episodes.end());
  }
  return {train.Flatten(), validation.Flatten()};
}

// A flow habit p(a | x): normalisers from the actions and the inputs' leading rows, then
// flow matching from the network's seed, its progress reported as epochs are.
TrainSummary TrainHabitFlow(FlowModel* flow, const Eigen::MatrixXd& x, const Eigen::MatrixXd& actions,
                            int num_normalized, const TrainOptions& options, FlowMatchingOptions flow_options) {
  flow->state = Normalizer::Fit(actions);
  flow->condition = Normalizer::FitLeading(x, num_normalized);
  SampleFlowData data(*flow, actions, x);
  flow_options.seed = options.seed;
  if (options.progress) {
    flow_options.progress = [&options](int iteration, int iterations, double loss) {
      options.progress({iteration, iterations, loss, std::numeric_limits<double>::quiet_NaN(), 0.0});
    };
  }
  const FlowMatchingSummary s = TrainFlowMatching(&flow->field, data, flow_options);
  TrainSummary summary;
  summary.epochs_run = summary.best_epoch = s.iterations;  // iterations, for a flow
  summary.best_validation_loss = std::numeric_limits<double>::quiet_NaN();
  summary.final_train_loss = s.final_loss;
  summary.samples_processed = int64_t{s.iterations} * flow_options.batch_size;
  summary.seconds = s.seconds;
  summary.train_loss = s.loss_curve;
  return summary;
}

}  // namespace

DynamicsFit FitDynamicsModel(const Dataset& data, const DynamicsSpec& spec,
                             const DynamicsTraining& training) {
  return FitDynamicsModel(data.Flatten(), data.metadata, spec, training);
}

DynamicsFit FitDynamicsModel(TransitionTable transitions, const DatasetMetadata& metadata, const DynamicsSpec& spec,
                             const DynamicsTraining& training) {
  training.train.Validate();
  hpn::internal::CheckNonNegative("FitDynamicsModel", "hinge_beta", training.hinge_beta);
  const TrainValidation split = SplitTransitionsByEpisode(std::move(transitions), training.train);
  const int dz = metadata.state.size(), da = metadata.action.size();

  std::mt19937_64 rng(DeriveSeed(training.train.seed, 1));
  DynamicsFit fit;
  fit.model = DynamicsModel(dz, da, spec, rng);
  const Eigen::MatrixXd inputs = DynamicsModel::Inputs(split.train.states, split.train.actions);
  const Eigen::MatrixXd validation_inputs =
      split.validation.size() > 0 ? DynamicsModel::Inputs(split.validation.states, split.validation.actions)
                                  : Eigen::MatrixXd();
  fit.summary = TrainRegression(&fit.model.mutable_network(), inputs, split.train.next_states, validation_inputs,
                                split.validation.next_states, dz + da,
                                {training.hinge_beta, training.hinge_margin, dz, da}, training.train);
  // Noise on held-out residuals (training residuals when there is no validation set).
  const TransitionTable& calibration = split.validation.size() > 0 ? split.validation : split.train;
  const Eigen::MatrixXd residuals =
      fit.model.PredictBatch(calibration.states, calibration.actions) - calibration.next_states;
  fit.model.set_noise(densities::DiagonalGaussian::FitToResiduals(residuals));
  fit.validation_mse = residuals.colwise().squaredNorm().mean();
  fit.num_train = split.train.size();
  fit.num_validation = split.validation.size();
  return fit;
}

namespace {

// One network's training inputs (with their validation split) and skip width.
struct TrainingPair {
  const Eigen::MatrixXd& x;
  const Eigen::MatrixXd& actions;
  const Eigen::MatrixXd& validation_x;
  const Eigen::MatrixXd& validation_actions;
  int skip_dim;
};

// Gaussian: least squares around the mean.
TrainSummary TrainNetwork(GaussianHabits* habits, int index, const TrainingPair& p, const TrainOptions& options,
                          const HabitTraining& /*training*/) {
  return TrainRegression(&habits->mutable_network(index), p.x, p.actions, p.validation_x, p.validation_actions,
                         p.skip_dim, {}, options);
}
// Mixture: maximum likelihood, network and head.
TrainSummary TrainNetwork(MixtureHabits* habits, int index, const TrainingPair& p, const TrainOptions& options,
                          const HabitTraining& /*training*/) {
  densities::MixtureHead head = habits->mixture_head(index);
  const TrainSummary summary = TrainMixture(&habits->mutable_network(index), &head, habits->spec().min_sigma, p.x,
                                            p.actions, p.validation_x, p.validation_actions, p.skip_dim, options);
  habits->set_mixture_head(index, std::move(head));
  return summary;
}
// Flow: flow matching.
TrainSummary TrainNetwork(FlowHabits* habits, int index, const TrainingPair& p, const TrainOptions& options,
                          const HabitTraining& training) {
  return TrainHabitFlow(&habits->mutable_flow(index), p.x, p.actions, p.skip_dim, options, training.flow);
}

// The noise of one density on held-out transitions: the residuals around its point
// prediction, or for a flow (whose point is an ODE solve, not its density's centre) the
// held-out actions' spread.
template <typename H>
densities::DiagonalGaussian NoiseOf(const H& habits, int operator_id, const Eigen::MatrixXd& states,
                         const Eigen::MatrixXd& commands, const Eigen::MatrixXd& actions) {
  return densities::DiagonalGaussian::FitToResiduals(habits.PredictBatch(operator_id, states, commands) - actions);
}
densities::DiagonalGaussian NoiseOf(const FlowHabits& /*habits*/, int /*operator_id*/, const Eigen::MatrixXd& /*states*/,
                         const Eigen::MatrixXd& /*commands*/, const Eigen::MatrixXd& actions) {
  return densities::DiagonalGaussian(Normalizer::Fit(actions).scale);
}

}  // namespace

densities::DiagonalGaussian HeldOutNoise(const HabitModel& model, int operator_id, const Eigen::MatrixXd& states,
                              const Eigen::MatrixXd& commands, const Eigen::MatrixXd& actions) {
  return std::visit([&](const auto& h) { return NoiseOf(h, operator_id, states, commands, actions); },
                    model.alternatives());
}

HabitFit FitHabitModel(const Dataset& data, const HabitSpec& spec, const HabitTraining& training) {
  training.train.Validate();
  hpn::internal::CheckInRange("FitHabitModel", "any_operator_fraction",
                              training.any_operator_fraction, 0.0, 1.0);
  const DatasetMetadata& m = data.metadata;
  std::mt19937_64 rng(DeriveSeed(training.train.seed, 2));
  HabitFit fit;
  fit.model = HabitModel(m.state.size(), m.command.size(), m.action.size(), m.num_operators(),
                         spec, rng);
  HabitModel& model = fit.model;
  const int dz = m.state.size(), du = m.command.size();

  // Inputs of a table, each transition with its own operator's code (or, for a share
  // drawn from the seed, the pooled "any operator" code).
  auto inputs_of = [&](const TransitionTable& t, double any_fraction, std::mt19937_64& draw) {
    Eigen::MatrixXd x(model.input_dim(), t.size());
    for (int64_t i = 0; i < t.size(); ++i) {
      const bool any = any_fraction > 0.0 && Uniform01(draw) < any_fraction;
      x.col(i) = model.Inputs(any ? HabitModel::kAnyOperator : t.operator_ids[i],
                              t.states.col(i), t.commands.col(i));
    }
    return x;
  };
  // The noise of operator k (or kAnyOperator) on held-out transitions `c`: fitted on data
  // the network did not see, so the likelihood is calibrated.
  auto fit_noise = [&](int operator_id, const TransitionTable& c) {
    model.set_noise(operator_id, HeldOutNoise(model, operator_id, c.states, c.commands, c.actions));
  };
  // Network `index` fitted to (x, actions), each density its own way.
  auto train_network = [&](int index, const Eigen::MatrixXd& x, const Eigen::MatrixXd& actions,
                           const Eigen::MatrixXd& xv, const Eigen::MatrixXd& validation_actions,
                           const TrainOptions& options) {
    const TrainingPair pair{x, actions, xv, validation_actions, dz + du};
    return std::visit([&](auto& h) { return TrainNetwork(&h, index, pair, options, training); },
                      model.mutable_alternatives());
  };

  if (spec.pooled) {
    const TrainValidation split = SplitEpisodesPerOperator(data, training.train);
    std::mt19937_64 draw(DeriveSeed(training.train.seed, 3));
    const Eigen::MatrixXd x = inputs_of(split.train, training.any_operator_fraction, draw);
    const Eigen::MatrixXd xv =
        split.validation.size() ? inputs_of(split.validation, 0.0, draw) : Eigen::MatrixXd();
    fit.summaries.push_back(train_network(0, x, split.train.actions, xv, split.validation.actions, training.train));
    const TransitionTable& c = split.validation.size() ? split.validation : split.train;
    for (int k = 0; k < m.num_operators(); ++k) {
      std::vector<int64_t> columns;
      for (int64_t i = 0; i < c.size(); ++i) {
        if (c.operator_ids[i] == k) columns.push_back(i);
      }
      if (columns.empty()) continue;  // an operator absent from the data keeps unit noise
      fit_noise(k, c.Select(columns));
    }
    fit_noise(HabitModel::kAnyOperator, c);
    return fit;
  }

  // K independent problems, one per thread; each writes only its own network, noise and
  // summary, and progress reports are serialised. Data-parallel over MPI ranks, they run
  // one after another on this thread: each step's allreduce must come in the same order
  // on every rank.
  fit.summaries.resize(m.num_operators());
  std::mutex progress_mutex;
  const auto fit_operator = [&](int k) {
    const Dataset only = Filter(data, [k](const Episode& e) { return e.operator_id == k; });
    if (only.episodes.empty()) return;  // an operator absent from the data keeps its initial network
    TrainOptions options = training.train;
    options.seed = DeriveSeed(training.train.seed, 100 + k);
    if (training.train.progress) {
      options.progress = [&, k](const TrainProgress& p) {
        const std::lock_guard<std::mutex> lock(progress_mutex);
        TrainProgress tagged = p;
        tagged.network = k;
        training.train.progress(tagged);
      };
    }
    const TrainValidation split = SplitEpisodes(only, options);
    const Eigen::MatrixXd x = model.Inputs(k, split.train.states, split.train.commands);
    const Eigen::MatrixXd xv = split.validation.size()
                                   ? model.Inputs(k, split.validation.states, split.validation.commands)
                                   : Eigen::MatrixXd();
    fit.summaries[k] = train_network(k, x, split.train.actions, xv, split.validation.actions, options);
    fit_noise(k, split.validation.size() ? split.validation : split.train);
  };
  if (training.train.ranks != nullptr && training.train.ranks->size() > 1) {
    for (int k = 0; k < m.num_operators(); ++k) fit_operator(k);
  } else {
    tbb::parallel_for(0, m.num_operators(), fit_operator);
  }
  return fit;
}

Precision HabitPrecision(const HabitSpec& spec, std::optional<Precision> asked) {
  if (spec.density == HabitDensity::kGaussian) return asked.value_or(TrainOptions{}.precision);
  if (asked == Precision::kFloat32) {
    hpn::internal::ThrowInvalidArgument("HabitPrecision", "precision",
                                        "float32 applies to gaussian habits only (mixture and flow habits train in "
                                        "float64).");
  }
  return Precision::kFloat64;
}

std::function<void(const TrainProgress&)> ProgressOverNetworks(ProgressBar* bar, int networks) {
  return [bar, epochs = std::vector<int>(networks, 0)](const TrainProgress& p) mutable {
    if (p.network >= static_cast<int>(epochs.size())) epochs.resize(p.network + 1, 0);
    epochs[p.network] = p.epoch;
    int64_t done = 0;
    int finished = 0;
    for (int e : epochs) {
      done += e;
      finished += e == p.num_epochs;
    }
    char status[96];
    std::snprintf(status, sizeof status, "networks done %d/%zu  loss %.3g", finished, epochs.size(), p.train_loss);
    bar->Update(done, status);
  };
}

}  // namespace hpn::models
