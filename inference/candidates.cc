#include "hpn/inference/candidates.h"

#include <algorithm>
#include <limits>
#include <numeric>
#include <string>

#include "hpn/internal/check.h"
#include "hpn/internal/comma_list.h"
#include "hpn/rng.h"
#include "hpn/statistics.h"

namespace hpn::inference {

std::vector<CandidateGenerator> ParseCandidateGenerators(std::string_view text) {
  std::vector<CandidateGenerator> out;
  for (std::string_view part : hpn::internal::SplitCommaList(text)) {
    out.push_back(ParseCandidateGenerator(part));
  }
  return out;
}

void CandidateOptions::Validate() const {
  constexpr const char* kFunction = "CandidateOptions::Validate";
  if (num_candidates < 2) {
    hpn::internal::ThrowInvalidArgument(kFunction, "num_candidates",
                                        "is " + std::to_string(num_candidates) +
                                            ", but a candidate set needs the truth and at least one alternative.");
  }
  if (generators.empty()) {
    hpn::internal::ThrowInvalidArgument(kFunction, "generators", "is empty: name a generator.");
  }
  hpn::internal::CheckNonNegative(kFunction, "ambiguity_scale", ambiguity_scale);
  hpn::internal::CheckPositive(kFunction, "other_operator_draws", other_operator_draws);
  hpn::internal::CheckPositive(kFunction, "neighbour_tries", neighbour_tries);
  FeasibleSet(1, feasible_probability);  // throws for a probability outside (0, 1)
  hpn::internal::CheckNonNegative(kFunction, "map_lambda", map_lambda);
  hpn::internal::CheckPositive(kFunction, "map_prior_sigma", map_prior_sigma);
  solver.Validate();
}

nlohmann::json CandidateOptions::ToJson() const {
  nlohmann::json names = nlohmann::json::array();
  for (CandidateGenerator g : generators) names.push_back(ToString(g));
  return {{"num_candidates", num_candidates},
          {"generators", names},
          {"ambiguity_scale", ambiguity_scale},
          {"other_operator_draws", other_operator_draws},
          {"neighbour_tries", neighbour_tries},
          {"feasible_probability", feasible_probability},
          {"map_lambda", map_lambda},
          {"map_prior_sigma", map_prior_sigma},
          {"solver", solver.ToJson()}};
}

std::vector<CandidateGenerator> CandidateOptions::SlotGenerators() const {
  std::vector<CandidateGenerator> slots;
  for (int i = 0; i < num_candidates - 1; ++i) slots.push_back(generators[i % generators.size()]);
  return slots;
}

ActionGuess ActionGuess::FromMetadata(const DatasetMetadata& m) {
  hpn::internal::CheckPositive("ActionGuess::FromMetadata", "dt", m.dt);
  ActionGuess guess{m.dt, {}};
  constexpr std::string_view kSuffix = "_velocity";
  for (int a = 0; a < m.action.size(); ++a) {
    const std::string& name = m.action.names[a];
    const std::string& unit = m.action.units[a];
    if (!name.ends_with(kSuffix) || !unit.ends_with("/s")) continue;
    const std::string state = name.substr(0, name.size() - kSuffix.size());
    const std::string state_unit = unit.substr(0, unit.size() - 2);
    for (int s = 0; s < m.state.size(); ++s) {
      if (m.state.names[s] == state && m.state.units[s] == state_unit) guess.pairs.push_back({a, s});
    }
  }
  return guess;
}

Eigen::VectorXd ActionGuess::Guess(const Eigen::VectorXd& start, const Eigen::VectorXd& next, int action_dim) const {
  Eigen::VectorXd a = Eigen::VectorXd::Zero(action_dim);
  for (const auto& [action, state] : pairs) {
    if (action < action_dim && state < start.size()) a[action] = (next[state] - start[state]) / dt;
  }
  return a;
}

CandidateSampler::CandidateSampler(const TransitionTable& pool, DynamicsView dynamics,
                                   std::optional<HabitsView> pooled, ActionGuess guess, CandidateOptions options,
                                   const densities::StateDensity* state_prior)
    : pool_(pool),
      dynamics_(dynamics),
      pooled_(pooled),
      state_prior_(state_prior),
      guess_(std::move(guess)),
      options_(std::move(options)),
      feasible_(dynamics.state_dim(), options_.feasible_probability) {
  options_.Validate();
  hpn::internal::CheckPositive("CandidateSampler", "dt", guess_.dt);
  const auto& g = options_.generators;
  if (pooled_ && std::find(g.begin(), g.end(), CandidateGenerator::kMap) != g.end() &&
      !std::isfinite(pooled_->LogDensityBound(kAnyOperator))) {
    hpn::internal::ThrowInvalidArgument("CandidateSampler",
                                        "the map generator solves a MAP past under the pooled habits, which are a "
                                        "flow (no least-squares form): drop map from the generators, or pool a "
                                        "gaussian or mixture habit model.");
  }
  if (pool.size() < 2) {
    hpn::internal::ThrowInvalidArgument("CandidateSampler", "the pool needs at least 2 transitions.");
  }
  hpn::internal::CheckSizeMatch("CandidateSampler", "pool.states.rows()", pool.states.rows(),
                                "the dynamics' state_dim()", dynamics.state_dim());
  for (int64_t i = 0; i < pool.size(); ++i) {
    by_task_phase_[{pool.task_ids[i], pool.phases[i]}].push_back(i);
  }
  // One step of motion per dimension: the unit of the ambiguity radius and of the
  // neighbours' distance.
  // One dimension at a time: a pool-sized temporary per dimension, not per state.
  motion_.resize(pool.states.rows());
  std::vector<double> v(pool.size());
  for (Eigen::Index d = 0; d < pool.states.rows(); ++d) {
    Eigen::Map<Eigen::VectorXd>(v.data(), pool.size()) = (pool.next_states.row(d) - pool.states.row(d)).cwiseAbs().transpose();
    motion_[d] = Median(v);
  }
  radius_ = options_.ambiguity_scale * motion_;
  unit_ = motion_.array().max(1e-12);
}

std::vector<int64_t> CandidateSampler::NearestStatesOfOtherEpisodes(int64_t target, int count) const {
  const Eigen::ArrayXd z = pool_.states.col(target).array();
  std::map<int64_t, std::pair<double, int64_t>> nearest_per_episode;
  for (int64_t j = 0; j < pool_.size(); ++j) {
    if (pool_.episode_ids[j] == pool_.episode_ids[target]) continue;
    const double d = ((pool_.states.col(j).array() - z) / unit_).matrix().squaredNorm();
    auto [it, inserted] = nearest_per_episode.try_emplace(pool_.episode_ids[j], d, j);
    if (!inserted && d < it->second.first) it->second = {d, j};
  }
  std::vector<std::pair<double, int64_t>> ranked;
  for (const auto& [episode, nearest] : nearest_per_episode) ranked.push_back(nearest);
  const size_t k = std::min<size_t>(count, ranked.size());
  std::partial_sort(ranked.begin(), ranked.begin() + k, ranked.end());
  std::vector<int64_t> out;
  for (size_t i = 0; i < k; ++i) out.push_back(ranked[i].second);
  return out;
}

std::vector<int64_t> CandidateSampler::NearestSuccessors(int64_t target, int count) const {
  const Eigen::VectorXd distance =
      (pool_.next_states.colwise() - pool_.next_states.col(target)).colwise().squaredNorm();
  std::vector<int64_t> order(pool_.size());
  std::iota(order.begin(), order.end(), 0);
  order.erase(order.begin() + target);
  const int k = std::min<int>(count, static_cast<int>(order.size()));
  std::partial_sort(order.begin(), order.begin() + k, order.end(), [&](int64_t a, int64_t b) {
    return distance[a] < distance[b] || (distance[a] == distance[b] && a < b);
  });
  order.resize(k);
  return order;
}

int64_t CandidateSampler::OtherOperatorMatch(int64_t target, std::mt19937_64& rng) const {
  const auto it = by_task_phase_.find({pool_.task_ids[target], pool_.phases[target]});
  std::vector<int64_t> others;
  for (int64_t j : it->second) {
    if (pool_.operator_ids[j] != pool_.operator_ids[target]) others.push_back(j);
  }
  if (others.empty()) return -1;
  // The nearest state among a few random draws keeps matching cheap and varied.
  int64_t best = -1;
  double best_distance = std::numeric_limits<double>::infinity();
  for (int draw = 0; draw < options_.other_operator_draws; ++draw) {
    const int64_t j = others[UniformIndex(rng, others.size())];
    const double d = (pool_.states.col(j) - pool_.states.col(target)).squaredNorm();
    if (d < best_distance) {
      best_distance = d;
      best = j;
    }
  }
  return best;
}

namespace {

// Removes the candidates in `slots` (ascending), keeping the truth's index right.
void DropSlots(CandidateSet& set, const std::vector<int>& slots) {
  std::vector<int> keep;
  for (int i = 0, next = 0; i < set.size(); ++i) {
    if (next < static_cast<int>(slots.size()) && slots[next] == i) {
      ++next;
    } else {
      keep.push_back(i);
    }
  }
  const Eigen::Map<const Eigen::VectorXi> index(keep.data(), static_cast<Eigen::Index>(keep.size()));
  set.states = Eigen::MatrixXd(set.states(Eigen::all, index));
  set.actions = Eigen::MatrixXd(set.actions(Eigen::all, index));
  std::vector<int> sources;
  for (int i : keep) sources.push_back(set.sources[i]);
  set.sources = std::move(sources);
  set.true_index = static_cast<int>(std::find(keep.begin(), keep.end(), set.true_index) - keep.begin());
}

}  // namespace

CandidateSet CandidateSampler::Sample(int64_t target, std::mt19937_64& rng) const {
  return std::move(SampleChunk({target}, rng).front());
}

std::vector<CandidateSet> CandidateSampler::SampleChunk(const std::vector<int64_t>& targets,
                                                        std::mt19937_64& rng) const {
  const int m = options_.num_candidates;
  const int dz = dynamics_.state_dim(), da = dynamics_.action_dim();
  // Pasts whose action waits for one batched inverse-dynamics solve. A feasible past has
  // its slot; a neighbours try is one of several per slot, the slots filled afterwards
  // with the tries that reach z'.
  struct PendingSolve {
    size_t set;
    int slot;  // -1 for a neighbours try
  };
  std::vector<PendingSolve> pending;
  std::vector<Eigen::VectorXd> starts, aims, guesses;
  std::vector<std::vector<int>> neighbour_slots(targets.size());  // per set: its neighbours slots
  std::vector<std::vector<size_t>> neighbour_tries(targets.size());  // per set: pending indices
  std::vector<CandidateSet> sets;
  for (int64_t target : targets) {
    if (target < 0 || target >= pool_.size()) {
      hpn::internal::ThrowInvalidArgument("CandidateSampler::Sample",
                                          "target " + std::to_string(target) + " is outside the pool.");
    }
    CandidateSet& set = sets.emplace_back();
    const size_t set_index = sets.size() - 1;
    set.states.resize(dz, m);
    set.actions.resize(da, m);
    set.sources.assign(m, -1);
    set.true_index = static_cast<int>(UniformIndex(rng, m));

    // Slots per generator, in turn; dataset neighbours are ranked once for all of them.
    const std::vector<CandidateGenerator> slots = options_.SlotGenerators();
    const int wanted_neighbours = static_cast<int>(std::count_if(slots.begin(), slots.end(), [](auto g) {
      return g == CandidateGenerator::kDataset || g == CandidateGenerator::kMap;
    }));
    const std::vector<int64_t> neighbours = NearestSuccessors(target, std::max(wanted_neighbours, 1));
    int next_neighbour = 0;

    const Eigen::VectorXd z = pool_.states.col(target), next = pool_.next_states.col(target);
    // It aims at z'* plus a draw of the physics noise: the candidate is then as likely
    // under physics as the truth is, rather than a perfect fit that beats it.
    const auto solve_action_later = [&](int slot, const Eigen::VectorXd& start) {
      Eigen::VectorXd initial = guess_.Guess(start, next, da);
      Eigen::VectorXd aim = next;
      for (int d = 0; d < dz; ++d) aim[d] += dynamics_.noise().sigma()[d] * StandardNormal(rng);
      pending.push_back({set_index, slot});
      starts.push_back(start);
      aims.push_back(std::move(aim));
      guesses.push_back(std::move(initial));
    };
    int slot = 0;
    for (int i = 0; i < m; ++i) {
      if (i == set.true_index) {
        set.states.col(i) = z;
        set.actions.col(i) = pool_.actions.col(target);
        continue;
      }
      const CandidateGenerator g = slots[slot++];
      set.sources[i] = static_cast<int>(g);
      switch (g) {
        case CandidateGenerator::kDataset: {
          const int64_t j = neighbours[next_neighbour++ % neighbours.size()];
          set.states.col(i) = pool_.states.col(j);
          set.actions.col(i) = pool_.actions.col(j);
          break;
        }
        case CandidateGenerator::kShuffled: {
          int64_t j = static_cast<int64_t>(UniformIndex(rng, pool_.size() - 1));
          if (j >= target) ++j;
          set.states.col(i) = z;
          set.actions.col(i) = pool_.actions.col(j);
          break;
        }
        case CandidateGenerator::kOtherOperator: {
          int64_t j = OtherOperatorMatch(target, rng);
          if (j < 0) {  // no other operator on this task and phase: fall back to shuffled
            j = static_cast<int64_t>(UniformIndex(rng, pool_.size() - 1));
            if (j >= target) ++j;
          }
          set.states.col(i) = z;
          set.actions.col(i) = pool_.actions.col(j);
          break;
        }
        case CandidateGenerator::kFeasible: {
          Eigen::VectorXd start = z;
          for (int d = 0; d < dz; ++d) start[d] += radius_[d] * StandardNormal(rng);
          set.states.col(i) = start;
          solve_action_later(i, start);
          break;
        }
        case CandidateGenerator::kNeighbours:
          neighbour_slots[set_index].push_back(i);  // filled after the solves
          break;
        case CandidateGenerator::kMap: {
          const int64_t j = neighbours[next_neighbour++ % neighbours.size()];
          PastProblem problem(dynamics_, next);
          if (pooled_) problem.WithHabit(*pooled_, kAnyOperator, pool_.commands.col(target), options_.map_lambda);
          if (state_prior_ != nullptr) {
            problem.WithStateDensity(*state_prior_);
          } else {
            problem.WithStatePrior(next, options_.map_prior_sigma);
          }
          const SolvedPast solved = SolvePast(problem, pool_.states.col(j), pool_.actions.col(j), options_.solver);
          set.solver_failures += !solved.summary.converged();
          set.states.col(i) = solved.state;
          set.actions.col(i) = solved.action;
          break;
        }
      }
    }
    // Neighbours: the nearest states of other episodes, `neighbour_tries` per slot.
    const int wanted = static_cast<int>(neighbour_slots[set_index].size());
    if (wanted > 0) {
      const std::vector<int64_t> tries = NearestStatesOfOtherEpisodes(target, wanted * options_.neighbour_tries);
      if (tries.empty()) {
        hpn::internal::ThrowInvalidArgument("CandidateSampler::Sample",
                                            "the neighbours generator needs a pool of at least 2 episodes.");
      }
      for (int64_t j : tries) {
        neighbour_tries[set_index].push_back(pending.size());
        solve_action_later(-1, pool_.states.col(j));
      }
    }
  }
  if (pending.empty()) return sets;

  const auto columns = [](const std::vector<Eigen::VectorXd>& v) {
    Eigen::MatrixXd out(v.front().size(), static_cast<Eigen::Index>(v.size()));
    for (size_t c = 0; c < v.size(); ++c) out.col(c) = v[c];
    return out;
  };
  const std::vector<SolvedPast> solved =
      SolveInverseDynamicsBatch(dynamics_, columns(starts), columns(aims), columns(guesses), options_.solver);
  for (size_t c = 0; c < pending.size(); ++c) {
    if (pending[c].slot < 0) continue;
    CandidateSet& set = sets[pending[c].set];
    set.solver_failures += !solved[c].summary.converged();
    set.actions.col(pending[c].slot) = solved[c].action;
  }
  // Each neighbours slot takes the nearest try that reaches z' (inside F). Slots that no
  // try fills are dropped: the set is smaller, never padded with pasts physics rules out.
  Eigen::VectorXd predicted(dz);
  for (size_t s = 0; s < sets.size(); ++s) {
    const std::vector<int>& slots = neighbour_slots[s];
    if (slots.empty()) continue;
    CandidateSet& set = sets[s];
    set.neighbour_slots = static_cast<int>(slots.size());
    const Eigen::VectorXd next = pool_.next_states.col(targets[s]);
    size_t filled = 0;
    for (size_t c : neighbour_tries[s]) {
      if (filled == slots.size()) break;
      dynamics_.Predict(starts[c].data(), solved[c].action.data(), predicted.data());
      if (!feasible_.Contains(dynamics_.noise().Mahalanobis2(predicted - next))) continue;
      set.states.col(slots[filled]) = starts[c];
      set.actions.col(slots[filled]) = solved[c].action;
      ++filled;
    }
    set.neighbours_filled = static_cast<int>(filled);
    if (filled < slots.size()) DropSlots(set, std::vector<int>(slots.begin() + filled, slots.end()));
  }
  return sets;
}

}  // namespace hpn::inference
