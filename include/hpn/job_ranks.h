// hpn/job_ranks.h: the processes of one job, and the few collectives hpn's work needs.
//
// A job is one process unless the MPI tool hpn-mpi installs its ranks (the library never
// links MPI; hpn-mpi's MpiRanks implements this interface on Boost.MPI). Work that splits
// across ranks is handed them in its options:
//   reverse scoring    rank r scores the trial chunks c with c % size == r; the records
//                      are gathered in chunk order, so the report does not depend on size
//   training steps     each rank takes its share of every minibatch; the gradients are
//                      summed over ranks (an allreduce) before the shared Adam step
//   seeded sweeps      rank r runs the seeds at positions i % size == r (RepeatOverSeeds)
//   outputs            rank 0 alone writes files (WriteFileAtomically asks CurrentRanks())
//
// Collectives must be called by every rank in the same order, from the thread that
// installed the ranks; hpn calls them only outside its parallel loops. Hand ranks to one
// level of work only (the CLI hands them to a command's top-level call): a spread sweep
// runs nested sweeps whole, but a spread run that handed its own scoring or training the
// ranks again would mismatch their collectives.
#ifndef HPN_JOB_RANKS_H_
#define HPN_JOB_RANKS_H_

#include <algorithm>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace hpn {

class JobRanks {
 public:
  virtual ~JobRanks() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  // Every rank's bytes, in rank order, on every rank.
  virtual std::vector<std::string> AllGather(const std::string& bytes) const = 0;
  // The element-wise sum over ranks, in place on every rank. Every rank receives the
  // same bytes (MpiRanks: reduced onto rank 0, then broadcast); the order of the
  // additions is the MPI library's, fixed for a given size.
  virtual void SumInPlace(std::span<double> values) const = 0;
  virtual void SumInPlace(std::span<float> values) const = 0;
  // Replaces `bytes` on every rank by rank 0's.
  virtual void Broadcast(std::string* bytes) const = 0;
};

// Every rank's JSON value, in rank order, on every rank: AllGather of its CBOR encoding
// (doubles bit-exact, so gathered records aggregate as one process's would).
std::vector<nlohmann::json> AllGatherJson(const JobRanks& ranks, const nlohmann::json& value);

// Sums `parts` (a step's gradients) and `loss` over the ranks in one collective, in
// place; returns the summed loss. `buffer` carries them and is reused between steps.
template <typename Scalar>
double SumPartsAndLoss(const JobRanks& ranks, const std::vector<std::span<Scalar>>& parts, double loss,
                       std::vector<Scalar>* buffer) {
  buffer->clear();
  for (std::span<Scalar> part : parts) buffer->insert(buffer->end(), part.begin(), part.end());
  buffer->push_back(static_cast<Scalar>(loss));
  ranks.SumInPlace(std::span<Scalar>(*buffer));
  size_t offset = 0;
  for (std::span<Scalar> part : parts) {
    std::copy_n(buffer->data() + offset, part.size(), part.data());
    offset += part.size();
  }
  return static_cast<double>(buffer->back());
}

// One process alone: rank 0 of 1, whose collectives do nothing.
const JobRanks& SingleProcessRanks();

// The job's ranks: SingleProcessRanks() unless a ScopedJobRanks is alive. Outputs ask it
// (rank 0 writes); work is split only where its options are handed ranks explicitly
// (ReverseScoringOptions::ranks, TrainOptions::ranks), never behind a caller's back.
const JobRanks& CurrentRanks();
inline bool IsRootRank() { return CurrentRanks().rank() == 0; }

// Installs `ranks` for the process for its lifetime (hpn-mpi's main makes one).
class ScopedJobRanks {
 public:
  explicit ScopedJobRanks(const JobRanks& ranks);
  ~ScopedJobRanks();
  ScopedJobRanks(const ScopedJobRanks&) = delete;
  ScopedJobRanks& operator=(const ScopedJobRanks&) = delete;

 private:
  const JobRanks* previous_;
};

// Rank `rank`'s contiguous share [first, first + count) of n items split over `size`
// ranks: the first n % size ranks take one more.
struct RankShare {
  int64_t first = 0;
  int64_t count = 0;
};
RankShare ShareOf(int64_t n, int rank, int size);

}  // namespace hpn

#endif  // HPN_JOB_RANKS_H_
