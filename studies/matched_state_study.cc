#include "hpn/studies/matched_state_study.h"

#include <algorithm>
#include <map>
#include <utility>

#include <Eigen/Core>

#include "hpn/internal/check.h"
#include "hpn/studies/seeded_runs.h"

namespace hpn::studies {

void MatchedStateOptions::Validate() const {
  hpn::internal::CheckPositive("MatchedStateOptions", "radius", radius);
  for (double r : radii) hpn::internal::CheckPositive("MatchedStateOptions", "radii", r);
}

nlohmann::json MatchedStateOptions::ToJson() const {
  return {{"radius", radius},
          {"radii", radii},
          {"matched", "another episode, the same task and waypoint (the same u), |z_i - z_j| <= radius (rad)"},
          {"classifier", "1-nearest neighbour in action among the matched neighbours"}};
}

namespace {

// The transitions of one (task, waypoint) group side by side.
struct Group {
  std::vector<Eigen::VectorXd> states, actions;
  std::vector<int> operators;
  std::vector<int64_t> episodes;
};

// The readouts at one radius, summed over transitions until Finish().
struct Tally {
  double radius = 0.0;
  int64_t transitions = 0, matched = 0, correct = 0, neighbours = 0;
  double s = 0.0, h = 0.0, neighbour_share = 0.0, majority_share = 0.0;

  // Figures over no matched transition are null, not a division by zero.
  nlohmann::json Finish() const {
    const double m = static_cast<double>(matched);
    if (matched == 0) {
      nlohmann::json empty = {{"radius", radius}, {"matched_fraction", 0.0}, {"matched_transitions", 0}};
      for (const char* key : {"s", "h", "s_over_h", "accuracy", "neighbour_share", "majority_share", "mean_neighbours"}) {
        empty[key] = nullptr;
      }
      return empty;
    }
    return {{"radius", radius},
            {"matched_fraction", static_cast<double>(matched) / static_cast<double>(transitions)},
            {"matched_transitions", matched},
            {"s", s / m},
            {"h", h / m},
            {"s_over_h", s / h},
            {"accuracy", static_cast<double>(correct) / m},
            {"neighbour_share", neighbour_share / m},
            {"majority_share", majority_share / m},
            {"mean_neighbours", static_cast<double>(neighbours) / m}};
  }
};

// Transition i of its group against every other episode's transitions within the radius.
void Read(const Group& g, size_t i, int num_operators, Tally& tally) {
  const double r2 = tally.radius * tally.radius;
  double between = 0.0, within = 0.0;
  int64_t n_between = 0, n_within = 0;
  std::vector<int64_t> per_operator(num_operators, 0);
  double nearest = 1e300;
  int nearest_operator = -1;
  for (size_t j = 0; j < g.states.size(); ++j) {
    if (g.episodes[j] == g.episodes[i] || (g.states[j] - g.states[i]).squaredNorm() > r2) continue;
    const double d2 = (g.actions[j] - g.actions[i]).squaredNorm();
    (g.operators[j] == g.operators[i] ? within : between) += d2;
    ++(g.operators[j] == g.operators[i] ? n_within : n_between);
    ++per_operator[g.operators[j]];
    if (d2 < nearest) nearest = d2, nearest_operator = g.operators[j];
  }
  ++tally.transitions;
  if (n_within == 0 || n_between == 0) return;  // matched on both sides, or not read
  const double n = static_cast<double>(n_within + n_between);
  ++tally.matched;
  tally.s += between / static_cast<double>(n_between);
  tally.h += within / static_cast<double>(n_within);
  tally.correct += nearest_operator == g.operators[i];
  tally.neighbours += n_within + n_between;
  tally.neighbour_share += static_cast<double>(n_within) / n;
  tally.majority_share += static_cast<double>(*std::max_element(per_operator.begin(), per_operator.end())) / n;
}

}  // namespace

nlohmann::json MatchedStates(const Dataset& data, const MatchedStateOptions& options) {
  options.Validate();
  const int k = data.metadata.num_operators();
  if (k < 2) hpn::internal::ThrowInvalidArgument("MatchedStates", "needs at least two operators.");
  std::map<std::pair<int, int>, Group> groups;
  for (const Episode& e : data.episodes) {
    for (int64_t t = 0; t < e.num_transitions(); ++t) {
      Group& g = groups[{e.task_id, e.phases[t]}];
      g.states.push_back(e.states.col(t));
      g.actions.push_back(e.actions.col(t));
      g.operators.push_back(e.operator_id);
      g.episodes.push_back(e.episode_id);
    }
  }
  std::vector<double> radii = options.radii;
  radii.insert(radii.begin(), options.radius);
  std::vector<Tally> tallies(radii.size());
  for (size_t r = 0; r < radii.size(); ++r) tallies[r].radius = radii[r];
  for (const auto& [key, g] : groups) {
    for (size_t i = 0; i < g.states.size(); ++i) {
      for (Tally& tally : tallies) Read(g, i, k, tally);
    }
  }
  if (tallies.front().matched == 0) {
    hpn::internal::ThrowInvalidArgument("MatchedStates", "no transition has matched neighbours of its own operator "
                                                         "and of another within radius " +
                                                             std::to_string(options.radius) + " rad: widen it.");
  }
  nlohmann::json report = tallies.front().Finish();
  report["curve"] = nlohmann::json::array();
  for (size_t r = 1; r < tallies.size(); ++r) report["curve"].push_back(tallies[r].Finish());
  return report;
}

nlohmann::json MatchedStatesOverWorlds(const StudyWorldOptions& world, const MatchedStateOptions& options,
                                       const std::vector<uint64_t>& seeds, const StudyContext& context) {
  CheckSeeds(seeds);
  int64_t done = 0;
  nlohmann::json report = RepeatOverSeeds(seeds, SeedScope::kPipeline, [&](uint64_t seed) {
    nlohmann::json record = MatchedStates(MakeStudyWorld(world, seed, {.f = false}).data, options);
    context.Progress("matched_state", ++done, static_cast<int64_t>(seeds.size()));
    return record;
  });
  nlohmann::json config = options.ToJson();
  config["world"] = world.ToJson();
  StampReport(report, "matched_state", context.command, config);
  return report;
}

}  // namespace hpn::studies
