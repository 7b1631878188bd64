#include "hpn/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numeric>
#include <sstream>

#include "hpn/atomic_file.h"
#include "hpn/internal/comma_list.h"
#include "hpn/error.h"
#include "hpn/internal/check.h"
#include "hpn/statistics.h"

namespace hpn {

namespace {

// JSON has no NaN or Inf (nlohmann would write null): refuse, naming the key.
void CheckFiniteNumbers(const nlohmann::json& value, const std::string& key) {
  if (value.is_number_float() && !std::isfinite(value.get<double>())) {
    internal::ThrowDomainError("WriteJsonReport",
                               "report value '" + key + "' is " +
                                   internal::FormatValue(value.get<double>()) +
                                   ", but must be finite.");
  }
  if (value.is_object()) {
    for (const auto& [k, v] : value.items()) {
      CheckFiniteNumbers(v, key.empty() ? k : key + "." + k);
    }
  } else if (value.is_array()) {
    for (size_t i = 0; i < value.size(); ++i) {
      CheckFiniteNumbers(value[i], key + "[" + std::to_string(i) + "]");
    }
  }
}

}  // namespace

void WriteJsonReport(const nlohmann::json& report, const std::filesystem::path& path) {
  CheckFiniteNumbers(report, "");
  WriteTextFileAtomically(path, [&](std::ostream& out) { out << report.dump(2) << "\n"; });
}

namespace {

// Fills mean and std at one node, recursing through objects and arrays. A node whose std
// is "discarded" has none: an integer that every run shares (a count, not a figure), a
// label, or an object or array made only of those.
void Aggregate(const std::vector<const nlohmann::json*>& nodes, nlohmann::json* mean,
               nlohmann::json* std_dev) {
  const nlohmann::json& first = *nodes.front();
  if (first.is_object()) {
    *mean = nlohmann::json::object();
    *std_dev = nlohmann::json::object();
    for (const auto& [key, unused] : first.items()) {
      std::vector<const nlohmann::json*> children;
      for (const nlohmann::json* n : nodes) {
        children.push_back(n->contains(key) ? &(*n)[key] : nullptr);
      }
      if (std::find(children.begin(), children.end(), nullptr) != children.end()) continue;
      nlohmann::json child_std;
      Aggregate(children, &(*mean)[key], &child_std);
      if (!child_std.is_discarded()) (*std_dev)[key] = std::move(child_std);
    }
    if (std_dev->empty()) *std_dev = nlohmann::json(nlohmann::json::value_t::discarded);  // nothing but constants
  } else if (first.is_array()) {
    *mean = nlohmann::json::array();
    *std_dev = nlohmann::json::array();
    bool any_std = false;
    for (size_t i = 0; i < first.size(); ++i) {
      std::vector<const nlohmann::json*> children;
      for (const nlohmann::json* n : nodes) {
        if (!n->is_array() || n->size() != first.size()) return;
        children.push_back(&(*n)[i]);
      }
      mean->push_back(nullptr);
      std_dev->push_back(nullptr);
      Aggregate(children, &mean->back(), &std_dev->back());
      if (std_dev->back().is_discarded()) {
        std_dev->back() = nullptr;
      } else {
        any_std = true;
      }
    }
    // An array of shared constants (a list of horizons) has no std at all.
    if (!any_std) *std_dev = nlohmann::json(nlohmann::json::value_t::discarded);
  } else if (first.is_number()) {
    bool shared_integer = first.is_number_integer();
    for (const nlohmann::json* n : nodes) {
      if (!n->is_number()) {
        *mean = *std_dev = nullptr;
        return;
      }
      shared_integer = shared_integer && n->is_number_integer() && *n == first;
    }
    if (shared_integer) {
      *mean = first;
      *std_dev = nlohmann::json(nlohmann::json::value_t::discarded);
      return;
    }
    std::vector<double> values;
    for (const nlohmann::json* n : nodes) values.push_back(n->get<double>());
    const MeanAndStd m = SampleMeanAndStd(values);
    *mean = m.mean;
    *std_dev = m.count > 1 ? nlohmann::json(m.std) : nlohmann::json(nullptr);
  } else if (first.is_null()) {
    *mean = *std_dev = nullptr;  // an undefined figure: undefined spread
  } else {
    // A string or a flag: a label, not a figure; null where the runs disagree.
    const bool shared = std::all_of(nodes.begin(), nodes.end(), [&](const nlohmann::json* n) { return *n == first; });
    *mean = shared ? first : nlohmann::json(nullptr);
    *std_dev = nlohmann::json(nlohmann::json::value_t::discarded);
  }
}

}  // namespace

nlohmann::json AggregateRuns(const std::vector<nlohmann::json>& runs) {
  if (runs.empty()) internal::ThrowInvalidArgument("AggregateRuns", "there are no runs.");
  std::vector<const nlohmann::json*> nodes;
  for (const nlohmann::json& r : runs) nodes.push_back(&r);
  nlohmann::json mean, std_dev;
  Aggregate(nodes, &mean, &std_dev);
  if (std_dev.is_discarded()) std_dev = nullptr;
  return {{"mean", mean}, {"std", std_dev}};
}

namespace {

// An arm7 world's difficulty as its world_config records it; null for other worlds and
// for files written before the presets existed.
nlohmann::json Difficulty(const DatasetMetadata& m) {
  const nlohmann::json config = nlohmann::json::parse(m.world_config_json, nullptr, false);
  if (config.is_discarded() || !config.is_object() || !config.contains("habit_preset")) return nullptr;
  nlohmann::json out;
  for (const char* key : {"preset", "habit_preset", "habit_spread", "action_noise_scale", "state_noise"}) {
    out[key] = config.value(key, nlohmann::json());
  }
  out["process_noise"] = config.contains("physics") ? config["physics"].value("process_noise", nlohmann::json())
                                                    : nlohmann::json();
  return out;
}

}  // namespace

nlohmann::json SummarizeDataset(const Dataset& d) {
  const DatasetMetadata& m = d.metadata;
  const int k = m.num_operators();
  const int da = m.action.size();
  std::vector<int64_t> episodes_per_operator(k, 0), transitions_per_operator(k, 0);
  std::vector<int64_t> episodes_per_task(m.num_tasks(), 0);
  std::vector<int64_t> transitions_per_task(m.num_tasks(), 0);
  std::vector<double> sum_norm(k, 0.0);
  // Success where the world records it (stack): per operator and over the dataset.
  std::vector<int64_t> recorded(k, 0), succeeded(k, 0);
  for (const Episode& e : d.episodes) {
    if (e.success) {
      recorded[e.operator_id] += 1;
      succeeded[e.operator_id] += *e.success ? 1 : 0;
    }
  }
  auto rate = [](int64_t hits, int64_t n) { return n > 0 ? nlohmann::json(static_cast<double>(hits) / n) : nlohmann::json(); };
  for (const Episode& e : d.episodes) {
    episodes_per_operator[e.operator_id] += 1;
    transitions_per_operator[e.operator_id] += e.num_transitions();
    episodes_per_task[e.task_id] += 1;
    transitions_per_task[e.task_id] += e.num_transitions();
    sum_norm[e.operator_id] += e.actions.colwise().norm().sum();
  }
  // Each operator's actions side by side, for their mean and spread.
  std::vector<Eigen::MatrixXd> actions(k);
  std::vector<Eigen::Index> filled(k, 0);
  for (int i = 0; i < k; ++i) actions[i].resize(da, transitions_per_operator[i]);
  for (const Episode& e : d.episodes) {
    actions[e.operator_id].middleCols(filled[e.operator_id], e.num_transitions()) = e.actions;
    filled[e.operator_id] += e.num_transitions();
  }
  nlohmann::json operators = nlohmann::json::array();
  for (int i = 0; i < k; ++i) {
    const double n = static_cast<double>(std::max<int64_t>(transitions_per_operator[i], 1));
    const RowMoments moments = actions[i].cols() > 0 ? RowMeanAndPopulationStd(actions[i])
                                                     : RowMoments{Eigen::VectorXd::Zero(da), Eigen::VectorXd::Zero(da)};
    const Eigen::VectorXd& mean = moments.mean;
    const Eigen::VectorXd& std_dev = moments.std;
    operators.push_back({
        {"operator_id", i},
        {"name", m.operator_names[i]},
        {"num_episodes", episodes_per_operator[i]},
        {"num_transitions", transitions_per_operator[i]},
        {"action_mean", std::vector<double>(mean.data(), mean.data() + da)},
        {"action_std", std::vector<double>(std_dev.data(), std_dev.data() + da)},
        {"action_norm_mean", sum_norm[i] / n},
        {"num_successes", succeeded[i]},
        {"success_rate", rate(succeeded[i], recorded[i])},
    });
  }
  nlohmann::json tasks = nlohmann::json::array();
  for (int i = 0; i < m.num_tasks(); ++i) {
    tasks.push_back({{"task_id", i},
                     {"name", m.task_names[i]},
                     {"num_episodes", episodes_per_task[i]},
                     {"num_transitions", transitions_per_task[i]}});
  }
  return {
      {"world", m.world},
      {"seed", m.seed},
      {"dt", m.dt},
      {"command_level", m.command_level},
      {"difficulty", Difficulty(m)},
      {"format_version", m.format_version},
      {"num_operators", k},
      {"num_tasks", m.num_tasks()},
      {"num_episodes", static_cast<int64_t>(d.episodes.size())},
      {"num_transitions", d.num_transitions()},
      {"state_dim", m.state.size()},
      {"action_dim", da},
      {"command_dim", m.command.size()},
      {"state_names", m.state.names},
      {"action_names", m.action.names},
      {"action_units", m.action.units},
      {"success_rate", rate(std::accumulate(succeeded.begin(), succeeded.end(), int64_t{0}),
                            std::accumulate(recorded.begin(), recorded.end(), int64_t{0}))},
      {"operators", operators},
      {"tasks", tasks},
      {"observations", m.observations.empty()
                           ? nlohmann::json(nullptr)
                           : nlohmann::json{{"cameras", m.observations.cameras},
                                            {"image_height", m.observations.image_height},
                                            {"image_width", m.observations.image_width},
                                            {"frames_per_camera", d.num_transitions() + static_cast<int64_t>(d.episodes.size())},
                                            {"nuisance_names", m.observations.nuisance_names}}},
  };
}

namespace {

std::string FormatFixed(const nlohmann::json& value, int digits) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", digits, value.get<double>());
  return text;
}

}  // namespace

std::string FormatDatasetSummary(const nlohmann::json& s) {
  std::ostringstream out;
  char line[256];
  out << "world " << s["world"].get<std::string>() << ", seed " << s["seed"].get<uint64_t>()
      << ", dt " << s["dt"].get<double>() << " s, command level "
      << s["command_level"].get<std::string>() << "\n";
  if (const auto& w = s.value("difficulty", nlohmann::json()); w.is_object()) {
    const auto text = [&](const char* key) { return w[key].is_string() ? w[key].get<std::string>() : "?"; };
    const auto number = [&](const char* key) { return w[key].is_number() ? w[key].get<double>() : std::nan(""); };
    out << "preset " << text("preset") << ", habit preset " << text("habit_preset") << " (spread "
        << number("habit_spread") << ", action noise x" << number("action_noise_scale") << "), process noise "
        << number("process_noise") << " rad, state noise " << number("state_noise") << " rad\n";
  }
  out << s["num_transitions"].get<int64_t>() << " transitions in "
      << s["num_episodes"].get<int64_t>() << " episodes; " << s["num_operators"].get<int>()
      << " operators, " << s["num_tasks"].get<int>() << " tasks; state "
      << s["state_dim"].get<int>() << ", action " << s["action_dim"].get<int>()
      << ", command " << s["command_dim"].get<int>() << " dims\n";
  if (const auto& o = s["observations"]; !o.is_null()) {
    out << "rendered frames: " << o["frames_per_camera"].get<int64_t>() << " per camera ("
        << internal::CommaList(o["cameras"].get<std::vector<std::string>>()) << "), "
        << o["image_height"].get<int>() << " x " << o["image_width"].get<int>() << " px, "
        << o["nuisance_names"].size() << " nuisance values per frame\n";
  }
  out << "\n";
  const std::string unit = s["action_units"].empty() ? "" : s["action_units"][0];
  const bool has_success = !s["success_rate"].is_null();
  std::snprintf(line, sizeof line, "%-10s %9s %12s %16s %16s%s\n", "operator", "episodes",
                "transitions", ("mean |a| " + unit).c_str(), ("mean std(a) " + unit).c_str(),
                has_success ? "   success" : "");
  out << line;
  for (const auto& o : s["operators"]) {
    double mean_std = 0.0;
    for (const auto& v : o["action_std"]) mean_std += v.get<double>();
    mean_std /= std::max<size_t>(o["action_std"].size(), 1);
    std::snprintf(line, sizeof line, "%-10s %9lld %12lld %16.4f %16.4f",
                  o["name"].get<std::string>().c_str(),
                  static_cast<long long>(o["num_episodes"].get<int64_t>()),
                  static_cast<long long>(o["num_transitions"].get<int64_t>()),
                  o["action_norm_mean"].get<double>(), mean_std);
    out << line;
    if (has_success) {
      std::snprintf(line, sizeof line, "  %8s", o["success_rate"].is_null() ? "-" : FormatFixed(o["success_rate"], 3).c_str());
      out << line;
    }
    out << "\n";
  }
  if (has_success) out << "success (A resting on B at the end): " << FormatFixed(s["success_rate"], 3) << " of the episodes\n";
  out << "\n";
  std::snprintf(line, sizeof line, "%-10s %9s %12s\n", "task", "episodes", "transitions");
  out << line;
  for (const auto& t : s["tasks"]) {
    std::snprintf(line, sizeof line, "%-10s %9lld %12lld\n",
                  t["name"].get<std::string>().c_str(),
                  static_cast<long long>(t["num_episodes"].get<int64_t>()),
                  static_cast<long long>(t["num_transitions"].get<int64_t>()));
    out << line;
  }
  return out.str();
}

}  // namespace hpn
