// hpn::JobRanks on MPI's world communicator (Boost.MPI over Open MPI), for hpn-mpi.
//
// Failures are agreed on, so that a failing job says why once: every collective first
// asks, on a communicator of its own, whether a rank has failed; a rank whose command
// failed answers that question once, at its end (AgreeOnFailures). The other ranks then
// learn it at their next collective, or at their own end, and the lowest failing rank
// alone reports.
#ifndef HPN_TOOL_MPI_MPI_RANKS_H_
#define HPN_TOOL_MPI_MPI_RANKS_H_

#include <optional>
#include <stdexcept>

#include <mpi.h>

#include <boost/mpi/communicator.hpp>

#include "hpn/job_ranks.h"

namespace hpn::mpi {

// Thrown from a collective when another rank's command has failed: this rank's command
// ends there; the failing rank says why.
class AnotherRankFailed : public std::runtime_error {
 public:
  explicit AnotherRankFailed(int rank) : std::runtime_error("rank " + std::to_string(rank) + " failed") {}
};

class MpiRanks final : public JobRanks {
 public:
  explicit MpiRanks(const boost::mpi::communicator& world);
  int rank() const override { return world_.rank(); }
  int size() const override { return world_.size(); }
  std::vector<std::string> AllGather(const std::string& bytes) const override;
  void SumInPlace(std::span<double> values) const override;
  void SumInPlace(std::span<float> values) const override;
  void Broadcast(std::string* bytes) const override;

  // Called once by every rank when its command has ended (failed or not): the lowest
  // failing rank, size() when none failed. A failing rank waits at most `patience_ms`
  // for the others (one may be stuck in a collective this rank left); nullopt then.
  std::optional<int> AgreeOnFailures(bool failed, int patience_ms) const;

 private:
  // Throws AnotherRankFailed when a rank has failed; every collective starts with it.
  void ThrowIfAnotherRankFailed() const;
  // One agreement: the minimum over ranks of `mine`, within `patience_ms` (-1: no limit).
  std::optional<int> Agree(int mine, int patience_ms) const;

  boost::mpi::communicator world_;
  boost::mpi::communicator agreements_;  // a duplicate of world_: agreements only
  mutable std::optional<int> lowest_failed_;  // learned in a collective
  // The agreement's buffers and request outlive a call that stopped waiting: MPI may still
  // complete the reduction into them later.
  mutable int agreement_mine_ = 0, agreement_lowest_ = 0;
  mutable MPI_Request agreement_request_ = MPI_REQUEST_NULL;
};

}  // namespace hpn::mpi

#endif  // HPN_TOOL_MPI_MPI_RANKS_H_
