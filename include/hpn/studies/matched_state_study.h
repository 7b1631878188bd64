// hpn/studies/matched_state_study.h: how much operator information is left at matched
// states (docs/method.md §3, "State-matched neighbourhoods").
//
// Two transitions are matched when they come from different episodes, share the task and
// the waypoint (so the same command u) and their states lie within `radius` rad of each
// other (Euclidean over the joints). For each transition i with matched neighbours of its
// own operator and of another:
//
//   S(i)  mean |a_i - a_j|^2 over matched j of other operators   (between operators)
//   H(i)  mean |a_i - a_j|^2 over matched j of the same operator (within an operator)
//
// S and H are their means over those transitions. A 1-nearest-neighbour classifier in
// action among i's matched neighbours names i's operator; its accuracy is read against
// the share of i's own operator among them (what a neighbour's label alone gives) and the
// majority share.
//
// S / H is above 1 even between identical operators: H averages over the few
// neighbouring episodes of one operator, S over many, and arm7's policy also reads what
// (z, u) leaves out (the step within the segment, the previous action, the pause
// counter). So S / H is read against its null: the operator labels permuted across the
// episodes of each task (`permutations` draws from `seed`, averaged), which keeps the
// episodes but removes any operator information; `excess_s_over_h` = S / H over the
// null's. The classifier needs no null: `excess_accuracy` = accuracy - neighbour_share,
// against a random neighbour's label in the same neighbourhoods. Both are about 1 and 0
// when matching leaves nothing of the operator (a test checks it on identical operators)
// and above them when operator information survives matching (the paper's S >~ H).
//
//   MatchedStateOptions options;                       // radius 0.1 rad, 5 permutations
//   MatchedStateRun r = MatchedStates(data, options);  // r.excess_s_over_h, r.excess_accuracy
#ifndef HPN_STUDIES_MATCHED_STATE_STUDY_H_
#define HPN_STUDIES_MATCHED_STATE_STUDY_H_

#include <cstdint>
#include <optional>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/dataset.h"
#include "hpn/internal/json_fields.h"
#include "hpn/studies/seeded_runs.h"
#include "hpn/studies/study_context.h"
#include "hpn/studies/study_world.h"

namespace hpn::studies {

struct MatchedStateOptions {
  double radius = 0.1;               // rad, Euclidean over the state
  std::vector<double> radii = {0.025, 0.05, 0.1, 0.2, 0.4};  // the curve beside it
  int permutations = 5;              // draws of the null (operators permuted within each task)
  uint64_t seed = 0;                 // of the permutations

  void Validate() const;
  nlohmann::json ToJson() const;
};

// The readouts at one radius; the figures over matched transitions are null (empty) where
// none matched.
struct MatchedFigures {
  double radius = 0.0;
  double matched_fraction = 0.0;
  int64_t matched_transitions = 0;
  std::optional<double> s, h, s_over_h, accuracy, neighbour_share, majority_share, mean_neighbours;

  HPN_JSON_FIELDS(MatchedFigures,
                  radius, matched_fraction, matched_transitions, s, h, s_over_h, accuracy, neighbour_share,
                  majority_share, mean_neighbours)
};

// The permutation null at the headline radius: the mean over the permutations that
// matched anything (empty when none did).
struct MatchedNull {
  std::optional<double> s_over_h, accuracy, neighbour_share, matched_fraction;

  HPN_JSON_FIELDS(MatchedNull, s_over_h, accuracy, neighbour_share, matched_fraction)
};

// The headline radius's figures, their null and excess, and the curve over options.radii.
struct MatchedStateRun : MatchedFigures {
  MatchedNull null;
  std::optional<double> excess_s_over_h;  // s_over_h / null.s_over_h
  double excess_accuracy = 0.0;           // accuracy - neighbour_share
  std::vector<MatchedFigures> curve;

  static constexpr auto Fields() {
    using hpn::internal::JsonField;
    using R = MatchedStateRun;
    return std::tuple_cat(MatchedFigures::Fields(),
                          std::tuple{JsonField{"null", &R::null}, JsonField{"excess_s_over_h", &R::excess_s_over_h},
                                     JsonField{"excess_accuracy", &R::excess_accuracy}, JsonField{"curve", &R::curve}});
  }
};

// Throws std::invalid_argument for fewer than two operators or no matched transition at
// `radius`.
MatchedStateRun MatchedStates(const Dataset& data, const MatchedStateOptions& options);

// kind "matched_state" over pipeline seeds: each seed draws its own world (all of it is
// read) and the null's permutations.
SeededRuns<MatchedStateRun> MatchedStatesOverWorlds(const StudyWorldOptions& world, const MatchedStateOptions& options,
                                                    const std::vector<uint64_t>& seeds,
                                                    const StudyContext& context = {});

}  // namespace hpn::studies

#endif  // HPN_STUDIES_MATCHED_STATE_STUDY_H_
