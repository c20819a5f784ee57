// Sweeps beyond one machine: under `mpirun -np N gymsim sweep ...` each rank
// runs the shard rank/N of the grid and rank 0 gathers the rows into the one
// CSV, identical to a single-process run. Built with -DGYMSIM_MPI=ON (OpenMPI).
#pragma once

#include <string>

namespace gymsim {

// An MPI session for the life of the object (MPI_Init .. MPI_Finalize) when the
// process was started by mpirun and gymsim was built with MPI; otherwise a
// single process (rank 0 of 1).
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool active() const { return active_; }

  // Concatenates every rank's text in rank order on rank 0 (others get "").
  std::string gather(const std::string& text) const;

 private:
  int rank_ = 0, size_ = 1;
  bool active_ = false;
};

// True when this build has MPI support.
bool mpi_available();

}  // namespace gymsim
