#include "hpn/studies/matched_state_study.h"

#include <algorithm>
#include <map>
#include <utility>

#include <Eigen/Core>

#include "hpn/internal/check.h"
#include "hpn/rng.h"
#include "hpn/studies/seeded_runs.h"

namespace hpn::studies {

void MatchedStateOptions::Validate() const {
  hpn::internal::CheckPositive("MatchedStateOptions", "radius", radius);
  for (double r : radii) hpn::internal::CheckPositive("MatchedStateOptions", "radii", r);
  hpn::internal::CheckPositive("MatchedStateOptions", "permutations", permutations);
}

nlohmann::json MatchedStateOptions::ToJson() const {
  return {{"radius", radius},
          {"radii", radii},
          {"permutations", permutations},
          {"matched", "another episode, the same task and waypoint (the same u), |z_i - z_j| <= radius (rad)"},
          {"classifier", "1-nearest neighbour in action among the matched neighbours"},
          {"null", "operator labels permuted across the episodes of each task"}};
}

namespace {

// The transitions of one (task, waypoint) group side by side.
struct Group {
  std::vector<Eigen::VectorXd> states, actions;
  std::vector<int64_t> episodes;  // index into the dataset's episodes
};

// The readouts at one radius, summed over transitions until Finish().
struct Tally {
  double radius = 0.0;
  int64_t transitions = 0, matched = 0, correct = 0, neighbours = 0;
  double s = 0.0, h = 0.0, neighbour_share = 0.0, majority_share = 0.0;

  // Figures over no matched transition are null, not a division by zero.
  MatchedFigures Finish() const {
    const double m = static_cast<double>(matched);
    MatchedFigures out{.radius = radius,
                       .matched_fraction = static_cast<double>(matched) / static_cast<double>(transitions),
                       .matched_transitions = matched};
    if (matched == 0) return out;
    out.s = s / m;
    out.h = h / m;
    out.s_over_h = s / h;
    out.accuracy = static_cast<double>(correct) / m;
    out.neighbour_share = neighbour_share / m;
    out.majority_share = majority_share / m;
    out.mean_neighbours = static_cast<double>(neighbours) / m;
    return out;
  }
};

// One transition's neighbours at one radius, under one labelling.
struct Neighbourhood {
  double between = 0.0, within = 0.0, nearest = 1e300;
  int64_t n_between = 0, n_within = 0;
  int nearest_operator = -1;
  std::vector<int64_t> per_operator;

  void Add(bool same, int op, double action_distance2) {
    (same ? within : between) += action_distance2;
    ++(same ? n_within : n_between);
    ++per_operator[op];
    if (action_distance2 < nearest) nearest = action_distance2, nearest_operator = op;
  }
  void AddTo(Tally& tally, int own) const {
    ++tally.transitions;
    if (n_within == 0 || n_between == 0) return;  // read only with neighbours on both sides
    const double n = static_cast<double>(n_within + n_between);
    ++tally.matched;
    tally.s += between / static_cast<double>(n_between);
    tally.h += within / static_cast<double>(n_within);
    tally.correct += nearest_operator == own;
    tally.neighbours += n_within + n_between;
    tally.neighbour_share += static_cast<double>(n_within) / n;
    tally.majority_share += static_cast<double>(*std::max_element(per_operator.begin(), per_operator.end())) / n;
  }
};

// A transition's matched neighbours at the headline radius: their episodes and action
// distances, kept so that the null's relabellings need not measure the states again.
struct Matches {
  int64_t episode = 0;
  std::vector<std::pair<int64_t, double>> neighbours;  // (episode index, |a_i - a_j|^2)
};

// Every transition of every group against the other episodes' transitions of its group,
// under the labelling `operator_of` (episode index -> operator), at every radius; the
// matches at radii[0] go to *headline.
std::vector<Tally> Read(const std::map<std::pair<int, int>, Group>& groups, const std::vector<int>& operator_of,
                        int num_operators, const std::vector<double>& radii, std::vector<Matches>* headline) {
  std::vector<Tally> tallies(radii.size());
  for (size_t r = 0; r < radii.size(); ++r) tallies[r].radius = radii[r];
  for (const auto& [key, g] : groups) {
    for (size_t i = 0; i < g.states.size(); ++i) {
      const int own = operator_of[g.episodes[i]];
      std::vector<Neighbourhood> around(radii.size());
      for (Neighbourhood& n : around) n.per_operator.assign(num_operators, 0);
      Matches& matches = headline->emplace_back();
      matches.episode = g.episodes[i];
      for (size_t j = 0; j < g.states.size(); ++j) {
        if (g.episodes[j] == g.episodes[i]) continue;
        const double z2 = (g.states[j] - g.states[i]).squaredNorm();
        double a2 = -1.0;  // computed once, for the first radius that holds j
        for (size_t r = 0; r < radii.size(); ++r) {
          if (z2 > radii[r] * radii[r]) continue;
          if (a2 < 0.0) a2 = (g.actions[j] - g.actions[i]).squaredNorm();
          const int op = operator_of[g.episodes[j]];
          around[r].Add(op == own, op, a2);
          if (r == 0) matches.neighbours.emplace_back(g.episodes[j], a2);
        }
      }
      for (size_t r = 0; r < radii.size(); ++r) around[r].AddTo(tallies[r], own);
    }
  }
  return tallies;
}

// The headline radius's tally under another labelling, from the matches Read kept.
Tally Relabelled(const std::vector<Matches>& headline, const std::vector<int>& operator_of, int num_operators,
                 double radius) {
  Tally tally;
  tally.radius = radius;
  for (const Matches& m : headline) {
    const int own = operator_of[m.episode];
    Neighbourhood around;
    around.per_operator.assign(num_operators, 0);
    for (const auto& [episode, a2] : m.neighbours) around.Add(operator_of[episode] == own, operator_of[episode], a2);
    around.AddTo(tally, own);
  }
  return tally;
}

// The operators permuted across the episodes of each task: the null labelling.
std::vector<int> PermutedWithinTasks(const Dataset& data, std::mt19937_64& rng) {
  std::map<int, std::vector<size_t>> by_task;
  for (size_t e = 0; e < data.episodes.size(); ++e) by_task[data.episodes[e].task_id].push_back(e);
  std::vector<int> labels(data.episodes.size());
  for (auto& [task, episodes] : by_task) {
    std::vector<int> ops;
    for (size_t e : episodes) ops.push_back(data.episodes[e].operator_id);
    Shuffle(ops, rng);
    for (size_t i = 0; i < episodes.size(); ++i) labels[episodes[i]] = ops[i];
  }
  return labels;
}

}  // namespace

MatchedStateRun MatchedStates(const Dataset& data, const MatchedStateOptions& options) {
  options.Validate();
  const int k = data.metadata.num_operators();
  if (k < 2) hpn::internal::ThrowInvalidArgument("MatchedStates", "needs at least two operators.");
  std::map<std::pair<int, int>, Group> groups;
  std::vector<int> operator_of;
  for (size_t index = 0; index < data.episodes.size(); ++index) {
    const Episode& e = data.episodes[index];
    operator_of.push_back(e.operator_id);
    for (int64_t t = 0; t < e.num_transitions(); ++t) {
      Group& g = groups[{e.task_id, e.phases[t]}];
      g.states.push_back(e.states.col(t));
      g.actions.push_back(e.actions.col(t));
      g.episodes.push_back(static_cast<int64_t>(index));
    }
  }
  std::vector<double> radii = options.radii;
  radii.insert(radii.begin(), options.radius);
  std::vector<Matches> headline;
  const std::vector<Tally> tallies = Read(groups, operator_of, k, radii, &headline);
  if (tallies.front().matched == 0) {
    hpn::internal::ThrowInvalidArgument("MatchedStates", "no transition has matched neighbours of its own operator "
                                                         "and of another within radius " +
                                                             std::to_string(options.radius) + " rad: widen it.");
  }
  MatchedStateRun run;
  static_cast<MatchedFigures&>(run) = tallies.front().Finish();
  // The null at the headline radius: the mean over permutations of each figure.
  std::mt19937_64 rng(DeriveSeed(options.seed, 0));
  double s_over_h = 0.0, accuracy = 0.0, neighbour_share = 0.0, matched_fraction = 0.0;
  int counted = 0;
  for (int p = 0; p < options.permutations; ++p) {
    const Tally t = Relabelled(headline, PermutedWithinTasks(data, rng), k, options.radius);
    if (t.matched == 0) continue;
    const MatchedFigures f = t.Finish();
    s_over_h += *f.s_over_h;
    accuracy += *f.accuracy;
    neighbour_share += *f.neighbour_share;
    matched_fraction += f.matched_fraction;
    ++counted;
  }
  if (counted > 0) {
    run.null = {s_over_h / counted, accuracy / counted, neighbour_share / counted, matched_fraction / counted};
    run.excess_s_over_h = *run.s_over_h / *run.null.s_over_h;
  }
  // The classifier against a random neighbour's label in the same neighbourhoods.
  run.excess_accuracy = *run.accuracy - *run.neighbour_share;
  for (size_t r = 1; r < tallies.size(); ++r) run.curve.push_back(tallies[r].Finish());
  return run;
}

SeededRuns<MatchedStateRun> MatchedStatesOverWorlds(const StudyWorldOptions& world, const MatchedStateOptions& options,
                                                    const std::vector<uint64_t>& seeds, const StudyContext& context) {
  CheckSeeds(seeds);
  int64_t done = 0;
  SeededRuns<MatchedStateRun> out =
      RepeatOverSeeds<MatchedStateRun>(seeds, SeedScope::kPipeline, context.ranks, [&](uint64_t seed) {
        MatchedStateOptions run = options;
        run.seed = seed;
        MatchedStateRun record = MatchedStates(MakeStudyWorld(world, seed, {.f = false}).data, run);
        context.Progress("matched_state", ++done, static_cast<int64_t>(seeds.size()));
        return record;
      });
  nlohmann::json config = options.ToJson();
  config["world"] = world.ToJson();
  StampReport(out.report, "matched_state", context.command, config);
  return out;
}

}  // namespace hpn::studies
