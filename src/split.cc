#include "hpn/split.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "hpn/internal/check.h"
#include "hpn/rng.h"

namespace hpn {

namespace {

int64_t GroupOf(const Episode& e, SplitAxis axis) {
  switch (axis) {
    case SplitAxis::kEpisode: return e.episode_id;
    case SplitAxis::kOperator: return e.operator_id;
    case SplitAxis::kTask: return e.task_id;
  }
  return 0;
}

}  // namespace

Dataset Filter(const Dataset& dataset, const std::function<bool(const Episode&)>& keep) {
  Dataset out;
  out.metadata = dataset.metadata;
  std::set<int64_t> kept;
  for (const Episode& e : dataset.episodes) {
    if (keep(e)) {
      out.episodes.push_back(e);
      kept.insert(e.episode_id);
    }
  }
  // Masks keep the episodes that are left.
  for (auto& [name, members] : out.metadata.masks) {
    std::erase_if(members, [&](int64_t id) { return !kept.count(id); });
  }
  return out;
}

std::vector<int64_t> DrawTestGroups(std::vector<int64_t> groups, double test_fraction, uint64_t seed) {
  constexpr const char* kFunction = "Split";
  if (!(test_fraction > 0.0 && test_fraction < 1.0)) {
    internal::ThrowDomainError(kFunction, "test_fraction",
                               "is " + internal::FormatValue(test_fraction) + ", but must be in (0, 1).");
  }
  if (groups.size() < 2) {
    internal::ThrowInvalidArgument(kFunction, "the dataset has " +
                                                  std::to_string(groups.size()) +
                                                  " group(s) on this axis, but a split "
                                                  "needs at least 2.");
  }
  std::mt19937_64 rng(seed);
  Shuffle(groups, rng);
  const size_t num_test = std::clamp<size_t>(
      static_cast<size_t>(std::llround(test_fraction * groups.size())), 1,
      groups.size() - 1);
  std::vector<int64_t> test_groups(groups.begin(), groups.begin() + num_test);
  std::sort(test_groups.begin(), test_groups.end());
  return test_groups;
}

DatasetSplit Split(const Dataset& dataset, SplitAxis axis, double test_fraction,
                   uint64_t seed) {
  // Groups in sorted order, so the draw depends on the seed and not on episode order.
  std::set<int64_t> group_set;
  for (const Episode& e : dataset.episodes) group_set.insert(GroupOf(e, axis));
  std::vector<int64_t> test_groups =
      DrawTestGroups(std::vector<int64_t>(group_set.begin(), group_set.end()), test_fraction, seed);
  const std::set<int64_t> test_set(test_groups.begin(), test_groups.end());

  DatasetSplit split;
  split.train = Filter(dataset, [&](const Episode& e) {
    return !test_set.contains(GroupOf(e, axis));
  });
  split.test = Filter(dataset, [&](const Episode& e) {
    return test_set.contains(GroupOf(e, axis));
  });
  split.test_groups = std::move(test_groups);
  return split;
}

}  // namespace hpn
