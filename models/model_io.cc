#include "hpn/models/model_io.h"

#include <fstream>
#include <sstream>
#include <string>

#include "hpn/atomic_file.h"
#include "hpn/error.h"
#include "hpn/internal/json_field.h"
#include "hpn/report.h"

namespace hpn::models {

namespace {

using hpn::internal::GetJsonField;
using Json = nlohmann::json;

std::vector<double> ToVector(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

Eigen::VectorXd ToEigen(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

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

// "prefix.key", or "key" at the top level.
std::string FieldName(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

// Reads a vector field and checks its length.
Eigen::VectorXd GetVector(const Json& j, const std::string& key, size_t size,
                          const std::string& source, const std::string& prefix) {
  const auto values = GetJsonField<std::vector<double>>(j, key, source, prefix);
  if (values.size() != size) {
    throw DatasetError(DatasetErrorKind::kDimensionMismatch, {source, FieldName(prefix, key)},
                       "has " + std::to_string(values.size()) + " values, expected " +
                           std::to_string(size));
  }
  return ToEigen(values);
}

Normalizer GetNormalizer(const Json& j, const std::string& key, int dim, const std::string& source,
                         const std::string& prefix) {
  const std::string field = FieldName(prefix, key);
  const Json& n = j.contains(key) ? j.at(key) : Json();
  if (!n.is_object()) {
    throw DatasetError(DatasetErrorKind::kMissingField, {source, field}, "the field is missing");
  }
  Normalizer out{GetVector(n, "mean", dim, source, field), GetVector(n, "scale", dim, source, field)};
  if (!(out.scale.array() > 0.0).all()) {
    throw DatasetError(DatasetErrorKind::kCorrupted, {source, field + ".scale"},
                       "every scale must be positive");
  }
  return out;
}

RegressionNetwork NetworkFromJson(const Json& j, int input_dim, int output_dim,
                                  const std::string& source, const std::string& prefix) {
  MlpSpec spec;
  spec.widths = GetJsonField<std::vector<int>>(j, "widths", source, prefix);
  try {
    spec.activation = ParseActivation(GetJsonField<std::string>(j, "activation", source, prefix));
    spec.Validate();
  } catch (const std::invalid_argument& e) {
    throw DatasetError(DatasetErrorKind::kCorrupted, {source, prefix}, e.what());
  }
  if (spec.input_dim() != input_dim || spec.output_dim() != output_dim) {
    throw DatasetError(DatasetErrorKind::kDimensionMismatch, {source, prefix + ".widths"},
                       "the network maps " + std::to_string(spec.input_dim()) + " -> " +
                           std::to_string(spec.output_dim()) + ", but the model needs " +
                           std::to_string(input_dim) + " -> " + std::to_string(output_dim));
  }
  const int skip = GetJsonField<int>(j, "skip_dim", source, prefix);
  if (skip < 0 || skip > std::min(input_dim, output_dim)) {
    throw DatasetError(DatasetErrorKind::kCorrupted, {source, prefix + ".skip_dim"},
                       "skip_dim " + std::to_string(skip) + " is out of range");
  }
  std::mt19937_64 unused(0);
  RegressionNetwork network(spec, skip, unused);
  network.set_normalizers(GetNormalizer(j, "input_normalizer", input_dim, source, prefix),
                          GetNormalizer(j, "output_normalizer", output_dim, source, prefix));
  network.mutable_mlp().set_parameters(
      GetVector(j, "parameters", spec.num_parameters(), source, prefix));
  return network;
}

DiagonalGaussian NoiseFromJson(const Json& sigma, int dim, const std::string& source,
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
  try {
    return DiagonalGaussian(ToEigen(values));
  } catch (const std::domain_error& e) {
    throw DatasetError(DatasetErrorKind::kCorrupted, {source, field}, e.what());
  }
}

// The file's JSON object; DatasetError if it is missing, empty or not a JSON object.
Json ReadJsonObject(const std::filesystem::path& path) {
  const std::string source = path.string();
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw DatasetError(DatasetErrorKind::kIo, {source}, "no such model file");
  }
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (text.str().empty()) {
    throw DatasetError(DatasetErrorKind::kEmptyFile, {source}, "the model file is empty");
  }
  Json j = Json::parse(text.str(), nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    throw DatasetError(DatasetErrorKind::kCorrupted, {source},
                       "not valid JSON (truncated or corrupted?)",
                       "train the model again or check the copy");
  }
  return j;
}

// Reads a model file and checks what every model file has: kind and version.
Json ReadModelFile(const std::filesystem::path& path, const std::string& kind) {
  const std::string source = path.string();
  const Json j = ReadJsonObject(path);
  if (!j.contains("hpn_model")) {
    throw DatasetError(DatasetErrorKind::kWrongFormat, {source, "hpn_model"},
                       "a JSON file, but not an hpn model");
  }
  const auto found = GetJsonField<std::string>(j, "hpn_model", source);
  if (found != kind) {
    throw DatasetError(DatasetErrorKind::kWrongFormat, {source, "hpn_model"},
                       "this is a " + found + " model, but a " + kind + " model is needed");
  }
  const int version = GetJsonField<int>(j, "format_version", source);
  if (version < 1 || version > kModelFormatVersion) {
    throw DatasetError(DatasetErrorKind::kWrongFormat, {source, "format_version"},
                       "model format version " + std::to_string(version) +
                           " is not supported (this hpn reads 1.." +
                           std::to_string(kModelFormatVersion) + ")",
                       "upgrade hpn to read newer files");
  }
  return j;
}

}  // namespace

void SaveDynamicsModel(const DynamicsModel& model, const Json& training,
                       const std::filesystem::path& path) {
  const Json j = {{"hpn_model", "dynamics"},
                  {"format_version", kModelFormatVersion},
                  {"kind", ToString(model.spec().kind)},
                  {"hidden", model.spec().hidden},
                  {"activation", ToString(model.spec().activation)},
                  {"state_dim", model.state_dim()},
                  {"action_dim", model.action_dim()},
                  {"networks", Json::array({NetworkToJson(model.network())})},
                  {"noise_sigma", ToVector(model.noise().sigma())},
                  {"training", training}};
  WriteJsonReport(j, path);
}

DynamicsModel LoadDynamicsModel(const std::filesystem::path& path) {
  const std::string source = path.string();
  const Json j = ReadModelFile(path, "dynamics");
  DynamicsSpec spec;
  try {
    spec.kind = ParseDynamicsKind(GetJsonField<std::string>(j, "kind", source));
    spec.activation = ParseActivation(GetJsonField<std::string>(j, "activation", source));
  } catch (const std::invalid_argument& e) {
    throw DatasetError(DatasetErrorKind::kCorrupted, {source, "kind"}, e.what());
  }
  spec.hidden = GetJsonField<std::vector<int>>(j, "hidden", source);
  const int dz = GetJsonField<int>(j, "state_dim", source);
  const int da = GetJsonField<int>(j, "action_dim", source);
  if (dz < 1 || da < 1) {
    throw DatasetError(DatasetErrorKind::kCorrupted, {source, "state_dim"},
                       "dimensions must be positive");
  }
  const auto networks = GetJsonField<Json>(j, "networks", source);
  if (!networks.is_array() || networks.size() != 1) {
    throw DatasetError(DatasetErrorKind::kDimensionMismatch, {source, "networks"},
                       "a dynamics model has exactly one network");
  }
  std::mt19937_64 unused(0);
  DynamicsModel model(dz, da, spec, unused);
  model.mutable_network() = NetworkFromJson(networks[0], dz + da, dz, source, "networks[0]");
  model.set_noise(NoiseFromJson(GetJsonField<Json>(j, "noise_sigma", source), dz, source,
                                "noise_sigma"));
  return model;
}

void SaveHabitModel(const HabitModel& model, const Json& training,
                    const std::filesystem::path& path) {
  Json networks = Json::array(), sigma = Json::array();
  for (int i = 0; i < model.num_networks(); ++i) networks.push_back(NetworkToJson(model.network(i)));
  for (int k = 0; k < model.num_operators(); ++k) sigma.push_back(ToVector(model.noise(k).sigma()));
  if (model.pooled()) sigma.push_back(ToVector(model.noise(HabitModel::kAnyOperator).sigma()));
  const Json j = {{"hpn_model", "habit"},
                  {"format_version", kModelFormatVersion},
                  {"pooled", model.pooled()},
                  {"hidden", model.spec().hidden},
                  {"activation", ToString(model.spec().activation)},
                  {"state_dim", model.state_dim()},
                  {"command_dim", model.command_dim()},
                  {"action_dim", model.action_dim()},
                  {"num_operators", model.num_operators()},
                  {"networks", networks},
                  {"noise_sigma", sigma},
                  {"training", training}};
  WriteJsonReport(j, path);
}

HabitModel LoadHabitModel(const std::filesystem::path& path) {
  const std::string source = path.string();
  const Json j = ReadModelFile(path, "habit");
  HabitSpec spec;
  spec.pooled = GetJsonField<bool>(j, "pooled", source);
  spec.hidden = GetJsonField<std::vector<int>>(j, "hidden", source);
  try {
    spec.activation = ParseActivation(GetJsonField<std::string>(j, "activation", source));
  } catch (const std::invalid_argument& e) {
    throw DatasetError(DatasetErrorKind::kCorrupted, {source, "activation"}, e.what());
  }
  const int dz = GetJsonField<int>(j, "state_dim", source);
  const int du = GetJsonField<int>(j, "command_dim", source);
  const int da = GetJsonField<int>(j, "action_dim", source);
  const int k = GetJsonField<int>(j, "num_operators", source);
  if (dz < 1 || du < 1 || da < 1 || k < 1) {
    throw DatasetError(DatasetErrorKind::kCorrupted, {source, "state_dim"},
                       "dimensions and num_operators must be positive");
  }
  std::mt19937_64 unused(0);
  HabitModel model(dz, du, da, k, spec, unused);
  const auto networks = GetJsonField<Json>(j, "networks", source);
  if (!networks.is_array() || static_cast<int>(networks.size()) != model.num_networks()) {
    throw DatasetError(DatasetErrorKind::kDimensionMismatch, {source, "networks"},
                       "expected " + std::to_string(model.num_networks()) + " networks");
  }
  const int input_dim = model.network(0).input_dim();
  for (int i = 0; i < model.num_networks(); ++i) {
    model.mutable_network(i) =
        NetworkFromJson(networks[i], input_dim, da, source, "networks[" + std::to_string(i) + "]");
  }
  const auto sigma = GetJsonField<Json>(j, "noise_sigma", source);
  const size_t expected = k + (spec.pooled ? 1 : 0);
  if (!sigma.is_array() || sigma.size() != expected) {
    throw DatasetError(DatasetErrorKind::kDimensionMismatch, {source, "noise_sigma"},
                       "expected " + std::to_string(expected) + " noise scales");
  }
  for (size_t i = 0; i < expected; ++i) {
    const int id = static_cast<int>(i) == k ? HabitModel::kAnyOperator : static_cast<int>(i);
    model.set_noise(id, NoiseFromJson(sigma[i], da, source, "noise_sigma[" + std::to_string(i) + "]"));
  }
  return model;
}

namespace {

Json NormalizerToJson(const Normalizer& n) { return {{"mean", ToVector(n.mean)}, {"scale", ToVector(n.scale)}}; }

}  // namespace

void SaveFlowModel(const FlowModel& flow, const Json& training, const std::filesystem::path& path) {
  const Json j = {{"hpn_model", "flow"},
                  {"format_version", kModelFormatVersion},
                  {"spec", flow.field.spec().ToJson()},
                  {"source", ToString(flow.source)},
                  {"state_normalizer", NormalizerToJson(flow.state)},
                  {"condition_normalizer", NormalizerToJson(flow.condition)},
                  {"parameters", ToVector(flow.field.network().parameters())},
                  {"training", training}};
  WriteJsonReport(j, path);
}

FlowModel LoadFlowModel(const std::filesystem::path& path) {
  const std::string source = path.string();
  const Json j = ReadModelFile(path, "flow");
  const Json spec_json = GetJsonField<Json>(j, "spec", source);
  VelocityFieldSpec spec;
  FlowModel flow;
  try {
    spec.state_dim = GetJsonField<int>(spec_json, "state_dim", source, "spec");
    spec.condition_dim = GetJsonField<int>(spec_json, "condition_dim", source, "spec");
    spec.hidden = GetJsonField<std::vector<int>>(spec_json, "hidden", source, "spec");
    spec.activation = ParseActivation(GetJsonField<std::string>(spec_json, "activation", source, "spec"));
    spec.Validate();
    flow.source = ParseToyDistribution(GetJsonField<std::string>(j, "source", source));
    std::mt19937_64 unused(0);
    flow = MakeFlowModel(spec, flow.source, unused);
  } catch (const std::invalid_argument& e) {
    throw DatasetError(DatasetErrorKind::kCorrupted, {source, "spec"}, e.what());
  }
  flow.state = GetNormalizer(j, "state_normalizer", spec.state_dim, source, "");
  flow.condition = GetNormalizer(j, "condition_normalizer", spec.condition_dim, source, "");
  flow.field.mutable_network().set_parameters(
      GetVector(j, "parameters", flow.field.network().num_parameters(), source, ""));
  return flow;
}

Json LoadModelTraining(const std::filesystem::path& path) {
  return ReadJsonObject(path).value("training", Json::object());
}

}  // namespace hpn::models
