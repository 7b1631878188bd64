// hpn/split.h: train / test splits by episode, operator or task.
//
// A split assigns whole groups (episodes, operators or tasks) to the test side, so no
// episode is cut in two. The choice is drawn from `seed` alone: same seed, same split.
// With kOperator the test side holds round(test_fraction * K) operators (at least one),
// which is the held-out-operator protocol of docs/method.md §3-4.
//
//   auto [train, test, held_out_operators] = hpn::Split(dataset, hpn::SplitAxis::kOperator, 0.125, 7);
#ifndef HPN_SPLIT_H_
#define HPN_SPLIT_H_

#include <cstdint>
#include <functional>
#include <vector>

#include "hpn/dataset.h"

namespace hpn {

enum class SplitAxis { kEpisode, kOperator, kTask };

struct DatasetSplit {
  Dataset train;
  Dataset test;
  std::vector<int64_t> test_groups;  // the episode, operator or task ids on the test side
};

// Throws std::invalid_argument if test_fraction is outside (0, 1) or the axis has fewer
// than two groups.
DatasetSplit Split(const Dataset& dataset, SplitAxis axis, double test_fraction,
                   uint64_t seed);

// The groups Split puts on the test side, from the distinct ids of an axis in ascending
// order: for splitting what is not a Dataset (a TransitionTable's episode ids) alike.
// Throws as Split does.
std::vector<int64_t> DrawTestGroups(std::vector<int64_t> groups, double test_fraction, uint64_t seed);

// The episodes for which `keep` is true, with the same metadata (masks keep the
// episodes that are left).
Dataset Filter(const Dataset& dataset, const std::function<bool(const Episode&)>& keep);

}  // namespace hpn

#endif  // HPN_SPLIT_H_
