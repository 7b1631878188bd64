#include "hpn/models/model_io.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <set>
#include <string>

#include "hpn/atomic_file.h"
#include "hpn/dataset_io.h"
#include "hpn/error.h"
#include "hpn/internal/check.h"
#include "hpn/internal/json_field.h"
#include "hpn/report.h"
#include "hpn/version.h"
#include "model_file.h"

namespace hpn::models {

using hpn::internal::GetJsonField;
using namespace model_file;  // NOLINT(build/namespaces): the checks every model file shares

namespace {

Json NetworkToJson(const RegressionNetwork& n) {
  return {{"widths", n.mlp().spec().widths},
          {"activation", ToString(n.mlp().spec().activation)},
          {"skip_dim", n.skip_dim()},
          {"input_normalizer",
           {{"mean", ToVector(n.input_normalizer().mean)},
            {"scale", ToVector(n.input_normalizer().scale)}}},
          {"output_normalizer",
           {{"mean", ToVector(n.output_normalizer().mean)},
            {"scale", ToVector(n.output_normalizer().scale)}}},
          {"parameters", ToVector(n.mlp().parameters())}};
}

// The parameter count of an MLP of these widths, or -1 beyond int (no file holds that
// many, and MlpSpec counts in int).
int64_t ParameterCount(const std::vector<int64_t>& widths) {
  int64_t total = 0;
  for (size_t l = 0; l + 1 < widths.size(); ++l) {
    total += (widths[l] + 1) * widths[l + 1];
    if (total > std::numeric_limits<int>::max()) return -1;
  }
  return total;
}

Normalizer GetNormalizer(const Json& j, const std::string& key, int dim, const std::string& source,
                         const std::string& prefix) {
  const std::string field = FieldName(prefix, key);
  const Json& n = j.contains(key) ? j.at(key) : Json();
  if (!n.is_object()) {
    throw DatasetError(DatasetErrorKind::kMissingField, {source, field}, "the field is missing");
  }
  Normalizer out{GetVector(n, "mean", dim, source, field), GetVector(n, "scale", dim, source, field)};
  CheckMagnitudes(out.mean, kMaxMean, "a mean of the training data in its own units",
                  source, field + ".mean");
  CheckScales(out.scale, source, field + ".scale");
  return out;
}

// A network whose widths must map input_dim -> output_dim (int64: the model's dims add up
// and a corrupted file can make the sum overflow int).
RegressionNetwork NetworkFromJson(const Json& j, int64_t input_dim, int64_t output_dim,
                                  const std::string& source, const std::string& prefix) {
  MlpSpec spec;
  spec.widths = GetWidths(j, "widths", 2, source, prefix);
  try {
    spec.activation = ParseActivation(GetJsonField<std::string>(j, "activation", source, prefix));
  } catch (const std::invalid_argument& e) {
    throw DatasetError(DatasetErrorKind::kCorrupted, {source, prefix + ".activation"}, e.what());
  }
  if (spec.input_dim() != input_dim || spec.output_dim() != output_dim) {
    throw DatasetError(DatasetErrorKind::kDimensionMismatch, {source, prefix + ".widths"},
                       "the network maps " + std::to_string(spec.input_dim()) + " -> " +
                           std::to_string(spec.output_dim()) + ", but the model needs " +
                           std::to_string(input_dim) + " -> " + std::to_string(output_dim));
  }
  const int skip = static_cast<int>(GetInteger(j, "skip_dim", 0, std::min(input_dim, output_dim),
                                               source, prefix));
  const Normalizer input = GetNormalizer(j, "input_normalizer", spec.input_dim(), source, prefix);
  const Normalizer output = GetNormalizer(j, "output_normalizer", spec.output_dim(), source, prefix);
  const Eigen::VectorXd parameters =
      GetVector(j, "parameters",
                ParameterCount(std::vector<int64_t>(spec.widths.begin(), spec.widths.end())),
                source, prefix);
  CheckMagnitudes(parameters, kMaxWeight,
                  "trained weights are O(1), and larger ones overflow float32 scoring",
                  source, FieldName(prefix, "parameters"));
  std::mt19937_64 unused(0);
  RegressionNetwork network(spec, skip, unused);
  network.set_normalizers(input, output);
  network.mutable_mlp().set_parameters(parameters);
  return network;
}

// The hidden widths a model's top level records must be those of its networks.
void CheckHidden(const std::vector<int>& hidden, const RegressionNetwork& network,
                 const std::string& source, const std::string& network_field) {
  const std::vector<int>& widths = network.mlp().spec().widths;
  if (std::vector<int>(widths.begin() + 1, widths.end() - 1) != hidden) {
    throw DatasetError(DatasetErrorKind::kDimensionMismatch, {source, "hidden"},
                       "the hidden widths disagree with " + network_field + ".widths");
  }
}

densities::DiagonalGaussian NoiseFromJson(const Json& sigma, int dim, const std::string& source,
                               const std::string& field) {
  std::vector<double> values;
  try {
    values = sigma.get<std::vector<double>>();
  } catch (const nlohmann::json::exception&) {
    throw DatasetError(DatasetErrorKind::kCorrupted, {source, field}, "expected a list of numbers");
  }
  if (static_cast<int>(values.size()) != dim) {
    throw DatasetError(DatasetErrorKind::kDimensionMismatch, {source, field},
                       "has " + std::to_string(values.size()) + " values, expected " +
                           std::to_string(dim));
  }
  Eigen::VectorXd scales = ToEigen(values);
  CheckScales(scales, source, field);  // finite and positive: densities::DiagonalGaussian accepts it
  return densities::DiagonalGaussian(std::move(scales));
}


Json NormalizerToJson(const Normalizer& n) { return {{"mean", ToVector(n.mean)}, {"scale", ToVector(n.scale)}}; }

// A flow's own fields (the flow file's, and each entry of a flow habit file's "flows").
Json FlowToJson(const FlowModel& flow) {
  return {{"spec", flow.field.spec().ToJson()},
          {"source", ToString(flow.source)},
          {"state_normalizer", NormalizerToJson(flow.state)},
          {"condition_normalizer", NormalizerToJson(flow.condition)},
          {"parameters", ToVector(flow.field.network().parameters())}};
}

FlowModel FlowFromJson(const Json& j, const std::string& source, const std::string& prefix) {
  const std::string spec_field = FieldName(prefix, "spec");
  const Json spec_json = GetJsonField<Json>(j, "spec", source, prefix);
  VelocityFieldSpec spec;
  spec.state_dim = GetDimension(spec_json, "state_dim", source, spec_field);
  spec.condition_dim = static_cast<int>(GetInteger(spec_json, "condition_dim", 0,
                                                   std::numeric_limits<int>::max(), source, spec_field));
  spec.hidden = GetWidths(spec_json, "hidden", 0, source, spec_field);
  // The field's input is (x, t, condition); counted in int64, as the dims may add up past int.
  std::vector<int64_t> widths = {int64_t{spec.state_dim} + 1 + spec.condition_dim};
  widths.insert(widths.end(), spec.hidden.begin(), spec.hidden.end());
  widths.push_back(spec.state_dim);
  const Eigen::VectorXd parameters = GetVector(j, "parameters", ParameterCount(widths), source, prefix);
  CheckMagnitudes(parameters, kMaxWeight,
                  "trained weights are O(1), and larger ones overflow float32 scoring", source,
                  FieldName(prefix, "parameters"));
  const Normalizer state = GetNormalizer(j, "state_normalizer", spec.state_dim, source, prefix);
  const Normalizer condition = GetNormalizer(j, "condition_normalizer", spec.condition_dim, source, prefix);
  FlowModel flow;
  try {
    spec.activation = ParseActivation(GetJsonField<std::string>(spec_json, "activation", source, spec_field));
    spec.Validate();
    const ToyDistribution distribution = ParseToyDistribution(GetJsonField<std::string>(j, "source", source, prefix));
    std::mt19937_64 unused(0);
    flow = MakeFlowModel(spec, distribution, unused);
  } catch (const std::logic_error& e) {  // invalid_argument, domain_error
    throw DatasetError(DatasetErrorKind::kCorrupted, {source, spec_field}, e.what());
  }
  flow.state = state;
  flow.condition = condition;
  flow.field.mutable_network().set_parameters(parameters);
  return flow;
}

}  // namespace

Json DynamicsModelToJson(const DynamicsModel& model, const Json& training) {
  return {{"hpn_model", "dynamics"},
                  {"format_version", kModelFormatVersion},
                  {"kind", ToString(model.spec().kind)},
                  {"hidden", model.spec().hidden},
                  {"activation", ToString(model.spec().activation)},
                  {"state_dim", model.state_dim()},
                  {"action_dim", model.action_dim()},
                  {"networks", Json::array({NetworkToJson(model.network())})},
                  {"noise_sigma", ToVector(model.noise().sigma())},
                  {"training", training}};
}

void SaveDynamicsModel(const DynamicsModel& model, const Json& training, const std::filesystem::path& path) {
  WriteJsonReport(DynamicsModelToJson(model, training), path);
}

DynamicsModel LoadDynamicsModel(const std::filesystem::path& path) {
  return DynamicsModelFromJson(ReadJsonObject(path), path.string());
}

DynamicsModel DynamicsModelFromJson(const Json& j, const std::string& source) {
  CheckModelHeader(j, "dynamics", source);
  DynamicsSpec spec;
  try {
    spec.kind = ParseDynamicsKind(GetJsonField<std::string>(j, "kind", source));
    spec.activation = ParseActivation(GetJsonField<std::string>(j, "activation", source));
  } catch (const std::invalid_argument& e) {
    throw DatasetError(DatasetErrorKind::kCorrupted, {source, "kind"}, e.what());
  }
  spec.hidden = GetWidths(j, "hidden", 0, source);
  const int dz = GetDimension(j, "state_dim", source);
  const int da = GetDimension(j, "action_dim", source);
  const auto networks = GetJsonField<Json>(j, "networks", source);
  if (!networks.is_array() || networks.size() != 1) {
    throw DatasetError(DatasetErrorKind::kDimensionMismatch, {source, "networks"},
                       "a dynamics model has exactly one network");
  }
  // The network first: its sizes are checked against its own arrays before the model
  // allocates anything from `hidden`.
  RegressionNetwork network =
      NetworkFromJson(networks[0], int64_t{dz} + da, dz, source, "networks[0]");
  CheckHidden(spec.kind == DynamicsKind::kLinear ? std::vector<int>{} : spec.hidden, network,
              source, "networks[0]");
  densities::DiagonalGaussian noise =
      NoiseFromJson(GetJsonField<Json>(j, "noise_sigma", source), dz, source, "noise_sigma");
  std::mt19937_64 unused(0);
  DynamicsModel model(dz, da, spec, unused);
  model.mutable_network() = std::move(network);
  model.set_noise(std::move(noise));
  return model;
}

void SaveInterfaceModel(const RegressionNetwork& g, int state_dim, int command_dim, const Json& training,
                        const std::filesystem::path& path) {
  const std::vector<int>& widths = g.mlp().spec().widths;
  const Json j = {{"hpn_model", "interface"},
                  {"format_version", kModelFormatVersion},
                  {"hidden", std::vector<int>(widths.begin() + 1, widths.end() - 1)},
                  {"state_dim", state_dim},
                  {"command_dim", command_dim},
                  {"action_dim", g.output_dim()},
                  {"networks", Json::array({NetworkToJson(g)})},
                  {"training", training}};
  WriteJsonReport(j, path);
}

RegressionNetwork LoadInterfaceModel(const std::filesystem::path& path) {
  const std::string source = path.string();
  const Json j = ReadModelFile(path, "interface");
  const int dz = GetDimension(j, "state_dim", source);
  const int du = GetDimension(j, "command_dim", source);
  const int da = GetDimension(j, "action_dim", source);
  const auto networks = GetJsonField<Json>(j, "networks", source);
  if (!networks.is_array() || networks.size() != 1) {
    throw DatasetError(DatasetErrorKind::kDimensionMismatch, {source, "networks"},
                       "an interface has exactly one network");
  }
  RegressionNetwork g = NetworkFromJson(networks[0], int64_t{dz} + du, da, source, "networks[0]");
  CheckHidden(GetWidths(j, "hidden", 0, source), g, source, "networks[0]");
  return g;
}

Json HabitModelToJson(const HabitModel& model, const Json& training) {
  const auto* flows = model.get_if<FlowHabits>();
  const auto* mixture = model.get_if<MixtureHabits>();
  const auto* gaussian = model.get_if<GaussianHabits>();
  Json networks = Json::array(), sigma = Json::array();
  for (int i = 0; i < model.num_networks(); ++i) {
    networks.push_back(flows     ? FlowToJson(flows->flow(i))
                       : mixture ? NetworkToJson(mixture->network(i))
                                 : NetworkToJson(gaussian->network(i)));
  }
  for (int k = 0; k < model.num_operators(); ++k) sigma.push_back(ToVector(model.noise(k).sigma()));
  if (model.pooled()) sigma.push_back(ToVector(model.noise(HabitModel::kAnyOperator).sigma()));
  Json j = {{"hpn_model", "habit"},
            {"format_version", kModelFormatVersion},
            {"pooled", model.pooled()},
            {"density", ToString(model.density())},
            {"hidden", model.spec().hidden},
            {"activation", ToString(model.spec().activation)},
            {"state_dim", model.state_dim()},
            {"command_dim", model.command_dim()},
            {"action_dim", model.action_dim()},
            {"num_operators", model.num_operators()},
            {flows ? "flows" : "networks", networks},
            {"noise_sigma", sigma},
            {"training", training}};
  if (flows) j["flow_tolerance"] = model.spec().flow_tolerance;
  if (mixture) {
    // The floors in the actions' units, one list per network (training sets them).
    Json floors = Json::array();
    for (int i = 0; i < model.num_networks(); ++i) floors.push_back(ToVector(mixture->mixture_head(i).min_sigma()));
    j["components"] = model.spec().components;
    j["min_sigma"] = model.spec().min_sigma;
    j["component_min_sigma"] = floors;
  }
  return j;
}

void SaveHabitModel(const HabitModel& model, const Json& training, const std::filesystem::path& path) {
  WriteJsonReport(HabitModelToJson(model, training), path);
}

HabitModel LoadHabitModel(const std::filesystem::path& path) {
  return HabitModelFromJson(ReadJsonObject(path), path.string());
}

HabitModel HabitModelFromJson(const Json& j, const std::string& source) {
  CheckModelHeader(j, "habit", source);
  HabitSpec spec;
  spec.pooled = GetJsonField<bool>(j, "pooled", source);
  spec.hidden = GetWidths(j, "hidden", 0, source);
  try {
    spec.activation = ParseActivation(GetJsonField<std::string>(j, "activation", source));
  } catch (const std::invalid_argument& e) {
    throw DatasetError(DatasetErrorKind::kCorrupted, {source, "activation"}, e.what());
  }
  const int dz = GetDimension(j, "state_dim", source);
  const int du = GetDimension(j, "command_dim", source);
  const int da = GetDimension(j, "action_dim", source);
  const int k = GetDimension(j, "num_operators", source);
  if (j.contains("density")) {  // files written before mixtures are Gaussian
    try {
      spec.density = ParseHabitDensity(GetJsonField<std::string>(j, "density", source));
    } catch (const std::invalid_argument& e) {
      throw DatasetError(DatasetErrorKind::kCorrupted, {source, "density"}, e.what());
    }
  }
  int64_t output_dim = da;
  if (spec.density == HabitDensity::kMixture) {
    spec.components = static_cast<int>(GetInteger(j, "components", 1, 1024, source));
    spec.min_sigma = GetJsonField<double>(j, "min_sigma", source);
    CheckScales(Eigen::VectorXd::Constant(1, spec.min_sigma), source, "min_sigma");
    output_dim = int64_t{spec.components} * (1 + 2 * int64_t{da});
  }
  const bool flows = spec.density == HabitDensity::kFlow;
  if (flows) {
    spec.flow_tolerance = GetJsonField<double>(j, "flow_tolerance", source);
    if (!(spec.flow_tolerance > 0.0 && spec.flow_tolerance < 1.0)) {
      throw DatasetError(DatasetErrorKind::kCorrupted, {source, "flow_tolerance"}, "must be in (0, 1)");
    }
  }
  // Counts are checked against the file's arrays before HabitModel allocates per operator.
  const char* networks_key = flows ? "flows" : "networks";
  const auto networks = GetJsonField<Json>(j, networks_key, source);
  const int64_t num_networks = spec.pooled ? 1 : k;
  if (!networks.is_array() || static_cast<int64_t>(networks.size()) != num_networks) {
    throw DatasetError(DatasetErrorKind::kDimensionMismatch, {source, networks_key},
                       "expected " + std::to_string(num_networks) + " " + networks_key);
  }
  const auto sigma = GetJsonField<Json>(j, "noise_sigma", source);
  const int64_t num_sigmas = int64_t{k} + (spec.pooled ? 1 : 0);
  if (!sigma.is_array() || static_cast<int64_t>(sigma.size()) != num_sigmas) {
    throw DatasetError(DatasetErrorKind::kDimensionMismatch, {source, "noise_sigma"},
                       "expected " + std::to_string(num_sigmas) + " noise scales");
  }
  // A pooled network also reads a one-hot operator code with an "any operator" slot.
  const int64_t input_dim = int64_t{dz} + du + (spec.pooled ? int64_t{k} + 1 : 0);
  std::vector<RegressionNetwork> loaded;
  std::vector<FlowModel> loaded_flows;
  for (int64_t i = 0; i < num_networks; ++i) {
    const std::string field = std::string(networks_key) + "[" + std::to_string(i) + "]";
    if (!flows) {
      loaded.push_back(NetworkFromJson(networks[i], input_dim, output_dim, source, field));
      CheckHidden(spec.hidden, loaded.back(), source, field);
      continue;
    }
    loaded_flows.push_back(FlowFromJson(networks[i], source, field));
    const VelocityFieldSpec& f = loaded_flows.back().field.spec();
    if (f.state_dim != da || f.condition_dim != input_dim || f.hidden != spec.hidden ||
        f.activation != spec.activation) {
      throw DatasetError(DatasetErrorKind::kDimensionMismatch, {source, field + ".spec"},
                         "the flow is not p(a | z, u) of the model's dimensions, hidden widths and activation");
    }
    // The point prediction maps the source's mode x0 = 0: a standard normal source.
    if (loaded_flows.back().source != ToyDistribution::kStandardNormal) {
      throw DatasetError(DatasetErrorKind::kCorrupted, {source, field + ".source"}, "must be standard_normal");
    }
  }
  std::vector<densities::DiagonalGaussian> noise;
  for (int64_t i = 0; i < num_sigmas; ++i) {
    noise.push_back(NoiseFromJson(sigma[i], da, source, "noise_sigma[" + std::to_string(i) + "]"));
  }
  std::mt19937_64 unused(0);
  HabitModel model(dz, du, da, k, spec, unused);
  for (int i = 0; i < num_networks; ++i) {
    if (auto* f = model.get_if<FlowHabits>()) f->mutable_flow(i) = std::move(loaded_flows[i]);
    if (auto* g = model.get_if<GaussianHabits>()) g->mutable_network(i) = std::move(loaded[i]);
    if (auto* m = model.get_if<MixtureHabits>()) m->mutable_network(i) = std::move(loaded[i]);
  }
  if (auto* mixture = model.get_if<MixtureHabits>()) {
    const auto floors = GetJsonField<Json>(j, "component_min_sigma", source);
    if (!floors.is_array() || static_cast<int64_t>(floors.size()) != num_networks) {
      throw DatasetError(DatasetErrorKind::kDimensionMismatch, {source, "component_min_sigma"},
                         "expected " + std::to_string(num_networks) + " lists of floors");
    }
    for (int i = 0; i < num_networks; ++i) {
      const std::string field = "component_min_sigma[" + std::to_string(i) + "]";
      Eigen::VectorXd floor = NoiseFromJson(floors[i], da, source, field).sigma();  // finite, positive, bounded
      mixture->set_mixture_head(i, densities::MixtureHead(spec.components, std::move(floor)));
    }
  }
  for (int i = 0; i < num_sigmas; ++i) {
    model.set_noise(i == k ? HabitModel::kAnyOperator : i, std::move(noise[i]));
  }
  return model;
}

void SaveStateDensity(const densities::StateDensity& density, const Json& training, const std::filesystem::path& path) {
  WriteJsonReport({{"hpn_model", "state_prior"},
                   {"format_version", kModelFormatVersion},
                   {"density", "mixture"},
                   {"state_dim", density.dim()},
                   {"components", density.components()},
                   {"component_min_sigma", ToVector(density.head().min_sigma())},
                   {"parameters", ToVector(density.parameters())},
                   {"training", training}},
                  path);
}

densities::StateDensity LoadStateDensity(const std::filesystem::path& path) {
  const std::string source = path.string();
  const Json j = ReadModelFile(path, "state_prior");
  const int dz = GetDimension(j, "state_dim", source);
  const int components = static_cast<int>(GetInteger(j, "components", 1, 1024, source));
  if (GetJsonField<std::string>(j, "density", source) != "mixture") {
    throw DatasetError(DatasetErrorKind::kCorrupted, {source, "density"}, "must be \"mixture\"");
  }
  Eigen::VectorXd floor = NoiseFromJson(GetJsonField<Json>(j, "component_min_sigma", source), dz, source,
                                        "component_min_sigma")
                              .sigma();  // finite, positive, bounded
  const densities::MixtureHead head(components, std::move(floor));
  Eigen::VectorXd y = GetVector(j, "parameters", head.raw_dim(), source, "");
  CheckMagnitudes(y, kMaxMean, "log-weights, means and log-scales in the states' units", source, "parameters");
  return densities::StateDensity(head, std::move(y));
}


void SaveFlowModel(const FlowModel& flow, const Json& training, const std::filesystem::path& path) {
  Json j = FlowToJson(flow);
  j["hpn_model"] = "flow";
  j["format_version"] = kModelFormatVersion;
  j["training"] = training;
  WriteJsonReport(j, path);
}

FlowModel LoadFlowModel(const std::filesystem::path& path) {
  return FlowFromJson(ReadModelFile(path, "flow"), path.string(), "");
}

Json LoadModelTraining(const std::filesystem::path& path) {
  return ReadJsonObject(path).value("training", Json::object());
}

namespace {

nlohmann::json DataRecord(const std::string& path, const DatasetMetadata& m, int64_t transitions, int64_t episodes) {
  return {{"path", path},
          {"world", m.world},
          {"seed", m.seed},
          {"num_operators", m.num_operators()},
          {"command_level", m.command_level},
          {"num_transitions", transitions},
          {"num_episodes", episodes}};
}

}  // namespace

nlohmann::json TrainingDataRecord(const std::string& path, const Dataset& data) {
  return DataRecord(path, data.metadata, data.num_transitions(), static_cast<int64_t>(data.episodes.size()));
}

nlohmann::json TrainingDataRecord(const std::string& path, const DatasetMetadata& metadata,
                                  const TransitionTable& transitions) {
  const std::set<int64_t> episodes(transitions.episode_ids.begin(), transitions.episode_ids.end());
  return DataRecord(path, metadata, transitions.size(), static_cast<int64_t>(episodes.size()));
}

nlohmann::json ModelRecord(const std::string& command, uint64_t seed, nlohmann::json config,
                           const std::string& data_path, const Dataset& data) {
  return ModelRecord(command, seed, std::move(config), TrainingDataRecord(data_path, data));
}

nlohmann::json ModelRecord(const std::string& command, uint64_t seed, nlohmann::json config, nlohmann::json dataset) {
  return {{"command", command},
          {"hpn_version", HPN_VERSION_STRING},
          {"seed", seed},
          {"config", std::move(config)},
          {"dataset", std::move(dataset)}};
}

}  // namespace hpn::models
