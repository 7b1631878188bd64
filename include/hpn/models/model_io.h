// hpn/models/model_io.h: save and load dynamics and habit models as JSON files.
//
// A model file is one JSON object:
//
//   {"hpn_model": "dynamics" | "habit" | "interface" | "state_prior", "format_version": 1,
//    ...dimensions and architecture..., "networks": [{widths, activation, skip_dim,
//    input_normalizer, output_normalizer, parameters}], "noise_sigma": [...],
//    "training": {...the configuration and seed that produced it...}}
//
// Doubles are written in shortest round-trip form, so a loaded model predicts bit for
// bit what the saved one did. Saving is atomic (hpn/atomic_file.h). Loading throws
// hpn::DatasetError naming the file and field for: a missing or unreadable file, a
// truncated or corrupted file, a model of the wrong kind, a newer format version, a
// missing field, dimensions that disagree (e.g. a parameter vector of the wrong
// length), a dataset given instead of a model file, and parameters no training run
// writes: a weight or bias beyond +/-1e6, a normaliser mean beyond +/-1e12, a scale or
// noise sigma outside [1e-12, 1e12] (model_io.cc says why), each named as e.g.
// `networks[0].parameters[123]`.
#ifndef HPN_MODELS_MODEL_IO_H_
#define HPN_MODELS_MODEL_IO_H_

#include <cstdint>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "hpn/dataset.h"
#include "hpn/models/dynamics/dynamics_model.h"
#include "hpn/models/dynamics/state_density_fit.h"
#include "hpn/models/flows/flow_model.h"
#include "hpn/models/habits/habit_model.h"

namespace hpn::models {

inline constexpr int kModelFormatVersion = 1;

// `training` is stored as is (the configuration, seed, dataset, summary).
void SaveDynamicsModel(const DynamicsModel& model, const nlohmann::json& training,
                       const std::filesystem::path& path);
DynamicsModel LoadDynamicsModel(const std::filesystem::path& path);

void SaveHabitModel(const HabitModel& model, const nlohmann::json& training,
                    const std::filesystem::path& path);
HabitModel LoadHabitModel(const std::filesystem::path& path);

// The same as JSON objects (a model file's content), for bindings and converters that
// build a model in memory: *FromJson applies every check Load* does, naming `source`
// where a file's path would be.
nlohmann::json DynamicsModelToJson(const DynamicsModel& model, const nlohmann::json& training);
DynamicsModel DynamicsModelFromJson(const nlohmann::json& j, const std::string& source);
nlohmann::json HabitModelToJson(const HabitModel& model, const nlohmann::json& training);
HabitModel HabitModelFromJson(const nlohmann::json& j, const std::string& source);

// The adapted interface g: [z; u] -> a (hpn adapt --save-interface), with the dynamics
// file it was adapted through and the world it was adapted on in `training`.
void SaveInterfaceModel(const RegressionNetwork& g, int state_dim, int command_dim, const nlohmann::json& training,
                        const std::filesystem::path& path);
RegressionNetwork LoadInterfaceModel(const std::filesystem::path& path);

// The state prior p(z) (hpn train state-prior): a mixture over states, densities/state_density.h.
void SaveStateDensity(const densities::StateDensity& density, const nlohmann::json& training, const std::filesystem::path& path);
densities::StateDensity LoadStateDensity(const std::filesystem::path& path);

// Flow models: see hpn/models/flows/flow_model.h.
void SaveFlowModel(const FlowModel& flow, const nlohmann::json& training, const std::filesystem::path& path);
FlowModel LoadFlowModel(const std::filesystem::path& path);

// What a model file records about the data it was trained on: path, world, seed,
// operators, command level, sizes.
nlohmann::json TrainingDataRecord(const std::string& path, const Dataset& data);
// The same of data read as a TransitionTable (its episodes counted by their ids).
nlohmann::json TrainingDataRecord(const std::string& path, const DatasetMetadata& metadata,
                                  const TransitionTable& transitions);

// The training record a model file carries: {"command", "hpn_version", "seed" (of the
// training), "config", "dataset" (TrainingDataRecord)}; callers add their own keys.
nlohmann::json ModelRecord(const std::string& command, uint64_t seed, nlohmann::json config,
                           const std::string& data_path, const Dataset& data);
nlohmann::json ModelRecord(const std::string& command, uint64_t seed, nlohmann::json config, nlohmann::json dataset);

// The "training" object of a saved model file.
nlohmann::json LoadModelTraining(const std::filesystem::path& path);

}  // namespace hpn::models

#endif  // HPN_MODELS_MODEL_IO_H_
