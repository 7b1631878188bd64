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
// majority share. With a = g(h, z, u), at matched (z, u) only the habit (and noise) is
// left: S ~ H and a classifier at its baseline mean matching removes the operator;
// S >~ H (the paper) means operator information survives matching.
//
//   MatchedStateOptions options;                      // radius 0.1 rad
//   nlohmann::json r = MatchedStates(data, options);  // r["s_over_h"], r["accuracy"]
#ifndef HPN_STUDIES_MATCHED_STATE_STUDY_H_
#define HPN_STUDIES_MATCHED_STATE_STUDY_H_

#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/dataset.h"
#include "hpn/studies/study_context.h"
#include "hpn/studies/study_world.h"

namespace hpn::studies {

struct MatchedStateOptions {
  double radius = 0.1;               // rad, Euclidean over the state
  std::vector<double> radii = {0.025, 0.05, 0.1, 0.2, 0.4};  // the curve beside it

  void Validate() const;
  nlohmann::json ToJson() const;
};

// {"radius", "matched_fraction", "s", "h", "s_over_h", "accuracy", "neighbour_share",
//  "majority_share", "mean_neighbours", "curve": [{"radius", ...}, ...]}. Throws
// std::invalid_argument for fewer than two operators or no matched transition at `radius`.
nlohmann::json MatchedStates(const Dataset& data, const MatchedStateOptions& options);

// kind "matched_state" over pipeline seeds: each seed draws its own world (all of it is read).
nlohmann::json MatchedStatesOverWorlds(const StudyWorldOptions& world, const MatchedStateOptions& options,
                                       const std::vector<uint64_t>& seeds, const StudyContext& context = {});

}  // namespace hpn::studies

#endif  // HPN_STUDIES_MATCHED_STATE_STUDY_H_
