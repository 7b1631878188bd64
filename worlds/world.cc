#include "hpn/worlds/world.h"

#include <cmath>

namespace hpn::worlds {

std::vector<int> Variables::StateIndices(Actuation actuation) const {
  std::vector<int> indices;
  for (size_t i = 0; i < state.size(); ++i) {
    if (state[i].actuation == actuation) indices.push_back(static_cast<int>(i));
  }
  return indices;
}

namespace {

// Infinite bounds as null: JSON has no infinity.
nlohmann::json Bound(double value) { return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(); }

nlohmann::json ListJson(const std::vector<Variable>& variables, bool with_actuation) {
  nlohmann::json list = nlohmann::json::array();
  for (const Variable& v : variables) {
    nlohmann::json j = {{"name", v.name}, {"unit", v.unit}, {"lower", Bound(v.lower)}, {"upper", Bound(v.upper)}};
    if (with_actuation) j["actuation"] = ToString(v.actuation);
    list.push_back(std::move(j));
  }
  return list;
}

std::vector<Variable> Named(const NamedDimensions& d) {
  std::vector<Variable> variables;
  for (int i = 0; i < d.size(); ++i) variables.push_back({.name = d.names[i], .unit = i < static_cast<int>(d.units.size()) ? d.units[i] : ""});
  return variables;
}

}  // namespace

nlohmann::json WorldSizes::ToJson() const {
  return {{"num_operators", num_operators},
          {"num_tasks", num_tasks},
          {"episodes_per_operator_task", episodes_per_operator_task},
          {"steps_per_episode", steps_per_episode}};
}

nlohmann::json Variables::ToJson() const {
  return {{"state", ListJson(state, true)}, {"action", ListJson(action, false)}, {"command", ListJson(command, false)}};
}

Variables VariablesOf(const DatasetMetadata& metadata) {
  return {Named(metadata.state), Named(metadata.action), Named(metadata.command)};
}

int World::pose_dims() const { return static_cast<int>(variables().state.size()); }

std::unique_ptr<models::ObservationModel> World::Scene(const models::RenderOptions&) const { return nullptr; }

std::unique_ptr<ClosedLoop> World::ClosedLoopOf(uint64_t) const { return nullptr; }

}  // namespace hpn::worlds
