#include "hpn/inference/candidates.h"

#include <algorithm>
#include <limits>
#include <numeric>
#include <string>

#include "hpn/internal/check.h"
#include "hpn/internal/comma_list.h"
#include "hpn/rng.h"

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
  hpn::internal::CheckNonNegative(kFunction, "feasible_state_noise", feasible_state_noise);
  hpn::internal::CheckPositive(kFunction, "other_operator_draws", other_operator_draws);
  hpn::internal::CheckNonNegative(kFunction, "map_lambda", map_lambda);
  hpn::internal::CheckPositive(kFunction, "map_prior_sigma", map_prior_sigma);
  solver.Validate();
}

nlohmann::json CandidateOptions::ToJson() const {
  nlohmann::json names = nlohmann::json::array();
  for (CandidateGenerator g : generators) names.push_back(ToString(g));
  return {{"num_candidates", num_candidates},
          {"generators", names},
          {"feasible_state_noise", feasible_state_noise},
          {"other_operator_draws", other_operator_draws},
          {"map_lambda", map_lambda},
          {"map_prior_sigma", map_prior_sigma},
          {"solver", solver.ToJson()}};
}

CandidateSampler::CandidateSampler(const TransitionTable& pool, DynamicsView dynamics,
                                   std::optional<HabitsView> pooled, double dt, CandidateOptions options)
    : pool_(pool), dynamics_(dynamics), pooled_(pooled), dt_(dt), options_(std::move(options)) {
  options_.Validate();
  hpn::internal::CheckPositive("CandidateSampler", "dt", dt);
  if (pool.size() < 2) {
    hpn::internal::ThrowInvalidArgument("CandidateSampler", "the pool needs at least 2 transitions.");
  }
  hpn::internal::CheckSizeMatch("CandidateSampler", "pool.states.rows()", pool.states.rows(),
                                "the dynamics' state_dim()", dynamics.state_dim());
  for (int64_t i = 0; i < pool.size(); ++i) {
    by_task_phase_[{pool.task_ids[i], pool.phases[i]}].push_back(i);
  }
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

CandidateSet CandidateSampler::Sample(int64_t target, std::mt19937_64& rng) const {
  return std::move(SampleChunk({target}, rng).front());
}

std::vector<CandidateSet> CandidateSampler::SampleChunk(const std::vector<int64_t>& targets,
                                                        std::mt19937_64& rng) const {
  const int m = options_.num_candidates;
  const int dz = dynamics_.state_dim(), da = dynamics_.action_dim();
  // Feasible slots wait for one batched inverse-dynamics solve: (set, slot) and the problem.
  std::vector<std::pair<size_t, int>> feasible_slots;
  std::vector<Eigen::VectorXd> feasible_starts, feasible_aims, feasible_guesses;
  std::vector<CandidateSet> sets;
  for (int64_t target : targets) {
    if (target < 0 || target >= pool_.size()) {
      hpn::internal::ThrowInvalidArgument("CandidateSampler::Sample",
                                          "target " + std::to_string(target) + " is outside the pool.");
    }
    CandidateSet& set = sets.emplace_back();
    set.states.resize(dz, m);
    set.actions.resize(da, m);
    set.sources.assign(m, -1);
    set.true_index = static_cast<int>(UniformIndex(rng, m));

    // Slots per generator, in turn; dataset neighbours are ranked once for all of them.
    std::vector<CandidateGenerator> slots;
    for (int i = 0; slots.size() < static_cast<size_t>(m - 1); ++i) {
      slots.push_back(options_.generators[i % options_.generators.size()]);
    }
    const int wanted_neighbours = static_cast<int>(std::count_if(slots.begin(), slots.end(), [](auto g) {
      return g == CandidateGenerator::kDataset || g == CandidateGenerator::kMap;
    }));
    const std::vector<int64_t> neighbours = NearestSuccessors(target, std::max(wanted_neighbours, 1));
    int next_neighbour = 0;

    const Eigen::VectorXd z = pool_.states.col(target), next = pool_.next_states.col(target);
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
          for (int d = 0; d < dz; ++d) start[d] += options_.feasible_state_noise * StandardNormal(rng);
          const Eigen::VectorXd guess = (next - start).head(std::min(dz, da)) / dt_;
          Eigen::VectorXd initial = Eigen::VectorXd::Zero(da);
          initial.head(guess.size()) = guess;
          // Aim at z'* plus a draw of the physics noise: the candidate is then as likely
          // under physics as the truth is, rather than a perfect fit that beats it.
          Eigen::VectorXd aim = next;
          for (int d = 0; d < dz; ++d) aim[d] += dynamics_.noise().sigma()[d] * StandardNormal(rng);
          set.states.col(i) = start;
          feasible_slots.emplace_back(sets.size() - 1, i);
          feasible_starts.push_back(std::move(start));
          feasible_aims.push_back(std::move(aim));
          feasible_guesses.push_back(std::move(initial));
          break;
        }
        case CandidateGenerator::kMap: {
          const int64_t j = neighbours[next_neighbour++ % neighbours.size()];
          PastProblem problem(dynamics_, next);
          if (pooled_) problem.WithHabit(*pooled_, kAnyOperator, pool_.commands.col(target), options_.map_lambda);
          problem.WithStatePrior(next, options_.map_prior_sigma);
          const SolvedPast solved = SolvePast(problem, pool_.states.col(j), pool_.actions.col(j), options_.solver);
          set.solver_failures += !solved.summary.converged();
          set.states.col(i) = solved.state;
          set.actions.col(i) = solved.action;
          break;
        }
      }
    }
  }
  if (!feasible_slots.empty()) {
    const auto columns = [](const std::vector<Eigen::VectorXd>& v) {
      Eigen::MatrixXd out(v.front().size(), static_cast<Eigen::Index>(v.size()));
      for (size_t c = 0; c < v.size(); ++c) out.col(c) = v[c];
      return out;
    };
    const std::vector<SolvedPast> solved = SolveInverseDynamicsBatch(
        dynamics_, columns(feasible_starts), columns(feasible_aims), columns(feasible_guesses), options_.solver);
    for (size_t c = 0; c < feasible_slots.size(); ++c) {
      CandidateSet& set = sets[feasible_slots[c].first];
      set.solver_failures += !solved[c].summary.converged();
      set.actions.col(feasible_slots[c].second) = solved[c].action;
    }
  }
  return sets;
}

}  // namespace hpn::inference
