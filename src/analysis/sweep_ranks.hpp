#pragma once
// SweepRanks: the processes that share one sweep. Started by mpirun (`mpirun -n 4 bipedsim
// sweep ...`), MPI is initialised and the ranks split the variants, each running its share on
// its own threads; rank 0 gathers every row and writes the one sweep.csv. Started alone (or in
// a build without MPI: CMake option BIPEDSIM_MPI), it is rank 0 of 1 and MPI is never touched,
// so a plain run pays no MPI start-up and needs no mpirun.
#include <cstddef>
#include <vector>

#include "analysis/sweep.hpp"

namespace bipedsim {

/// Whether this process was started by an MPI launcher (its environment names a rank) and
/// bipedsim was built with MPI.
bool launched_by_mpirun();

class SweepRanks {
 public:
  /// Initialises MPI when launched_by_mpirun(); else rank 0 of 1.
  SweepRanks();
  ~SweepRanks();  ///< finalises MPI if this initialised it
  SweepRanks(const SweepRanks&) = delete;
  SweepRanks& operator=(const SweepRanks&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  /// Ranks on this machine (this one included): the cores are theirs to share.
  int ranks_on_this_machine() const { return local_size_; }

  /// This rank's share of `variant_count` variants: every size()-th from rank() on (round
  /// robin, so cheap and costly regions of a grid spread over the ranks).
  std::vector<std::size_t> share(std::size_t variant_count) const;

  /// On rank 0: the rows of every rank, in variant order (`variant_count` of them); on the
  /// other ranks: empty. `mine` are this rank's rows; `setup` fixes each row's width.
  std::vector<SweepRow> gather(const SweepSetup& setup, std::vector<SweepRow> mine,
                               std::size_t variant_count) const;

 private:
  int rank_ = 0, size_ = 1, local_size_ = 1;
  [[maybe_unused]] bool initialised_ = false;  // used only with MPI (BIPEDSIM_HAVE_MPI)
};

}  // namespace bipedsim
