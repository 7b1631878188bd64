#include "model_flags.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <utility>

#include "hpn/dataset_io.h"
#include "hpn/models/model_io.h"

namespace hpn::cli {

Dataset ReadDatasetFlag(const Flags& flags, const std::string& flag, const std::string& path) {
  return flags.Load(flag, [&] { return ReadDataset(path); });
}

void AddMaxMemoryFlag(Flags& flags, std::string* text) {
  flags.Add("max-memory", text,
            "--data is read a chunk of episodes at a time, at most this much (K, M, G); memory then holds the chunk "
            "and the transitions the command keeps; results do not depend on it");
}

int64_t MaxMemoryFlag(const Flags& flags, const std::string& text) {
  return flags.CheckFlag("max-memory", [&] { return ParseByteSize(text, "max_memory"); });
}

std::unique_ptr<EpisodeStream> OpenStreamFlag(const Flags& flags, const std::string& flag, const std::string& path) {
  return flags.Load(flag, [&] { return OpenEpisodeStream(path); });
}

models::DynamicsModel LoadDynamicsFlag(const Flags& flags, const std::string& flag, const std::string& path) {
  return flags.Load(flag, [&] { return models::LoadDynamicsModel(path); });
}

models::HabitModel LoadHabitsFlag(const Flags& flags, const std::string& flag, const std::string& path, HabitKind kind) {
  models::HabitModel g = flags.Load(flag, [&] { return models::LoadHabitModel(path); });
  if (kind == HabitKind::kPerOperator && g.pooled()) {
    flags.Fail("--" + flag + " " + path + " is a pooled habit model; this needs per-operator habits (hpn train habit)");
  }
  if (kind == HabitKind::kPooled && !g.pooled()) {
    flags.Fail("--" + flag + " " + path +
               " holds per-operator habits; this needs a pooled habit model (hpn train habit --pooled)");
  }
  return g;
}

models::FlowModel LoadFlowFlag(const Flags& flags, const std::string& flag, const std::string& path) {
  return flags.Load(flag, [&] { return models::LoadFlowModel(path); });
}

std::optional<densities::StateDensity> LoadStatePriorFlag(const Flags& flags, const std::string& flag,
                                                       const std::string& path, const DatasetMetadata& data) {
  if (!flags.Given(flag) || path == "none") return std::nullopt;
  densities::StateDensity prior = flags.Load(flag, [&] { return models::LoadStateDensity(path); });
  if (prior.dim() != data.state.size()) {
    flags.Fail("--" + flag + " is a density over " + std::to_string(prior.dim()) + " state dimensions, but --data has " +
               std::to_string(data.state.size()));
  }
  WarnIfTrainedElsewhere(path, data);
  return prior;
}

void CheckFits(const Flags& flags, const models::DynamicsModel& f, const std::string& model_flag,
               const DatasetMetadata& m, const std::string& data_flag) {
  if (f.state_dim() != m.state.size() || f.action_dim() != m.action.size()) {
    flags.Fail("--" + model_flag + " maps (state " + std::to_string(f.state_dim()) + ", action " +
               std::to_string(f.action_dim()) + "), but --" + data_flag + " has state " +
               std::to_string(m.state.size()) + ", action " + std::to_string(m.action.size()));
  }
}

void CheckFits(const Flags& flags, const models::HabitModel& g, const std::string& model_flag,
               const DatasetMetadata& m, const std::string& data_flag) {
  if (g.state_dim() != m.state.size() || g.command_dim() != m.command.size() || g.action_dim() != m.action.size()) {
    flags.Fail("--" + model_flag + " maps (state " + std::to_string(g.state_dim()) + ", command " +
               std::to_string(g.command_dim()) + ") to action " + std::to_string(g.action_dim()) + ", but --" +
               data_flag + " has state " + std::to_string(m.state.size()) + ", command " +
               std::to_string(m.command.size()) + ", action " + std::to_string(m.action.size()));
  }
  if (g.num_operators() != m.num_operators()) {
    flags.Fail("--" + model_flag + " knows " + std::to_string(g.num_operators()) + " operators, but --" + data_flag +
               " has " + std::to_string(m.num_operators()));
  }
}

void WarnIfTrainedElsewhere(const std::string& model_path, const DatasetMetadata& data) {
  nlohmann::json record;
  try {
    record = models::LoadModelTraining(model_path);
  } catch (const std::exception&) {
    return;  // the loader already read the file; a record it cannot give is not a warning
  }
  if (!record.is_object() || !record.contains("dataset") || !record["dataset"].is_object()) return;
  const nlohmann::json& trained = record["dataset"];
  std::string world;
  uint64_t seed = 0;
  int operators = 0;
  try {
    world = trained.value("world", std::string());
    seed = trained.value("seed", uint64_t{0});
    operators = trained.value("num_operators", data.num_operators());
  } catch (const nlohmann::json::exception&) {
    return;  // a record of other types: nothing to compare, as with no record
  }
  if (world == data.world && seed == data.seed && operators == data.num_operators()) return;
  const auto describe = [](const std::string& w, uint64_t s, int k) {
    return w + " (seed " + std::to_string(s) + ", " + std::to_string(k) + (k == 1 ? " operator)" : " operators)");
  };
  std::cerr << "hpn " << CurrentCommand() << ": warning: " << model_path << " was trained on "
            << describe(world, seed, operators) << " but the data is "
            << describe(data.world, data.seed, data.num_operators()) << "\n";
}

std::string Figure(double value, const char* format) {
  if (!std::isfinite(value)) return "n/a";
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

std::string Figure(const nlohmann::json& value, const char* format) {
  return value.is_number() ? Figure(value.get<double>(), format) : "n/a";
}

}  // namespace hpn::cli
