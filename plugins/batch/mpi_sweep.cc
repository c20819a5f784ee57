#include "plugins/batch/mpi_sweep.h"

#include <cstdlib>
#include <stdexcept>
#include <vector>

#ifdef GYMSIM_WITH_MPI
// the C API only (OpenMPI would pull in its deprecated C++ bindings)
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace gymsim {

bool mpi_available() {
#ifdef GYMSIM_WITH_MPI
  return true;
#else
  return false;
#endif
}

MpiSession::MpiSession() {
#ifdef GYMSIM_WITH_MPI
  // only under a launcher: a plain `gymsim sweep` stays a single process
  if (!std::getenv("OMPI_COMM_WORLD_SIZE") && !std::getenv("PMI_SIZE")) return;
  if (MPI_Init(nullptr, nullptr) != MPI_SUCCESS) throw std::runtime_error("MPI_Init failed");
  active_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
#endif
}

MpiSession::~MpiSession() {
#ifdef GYMSIM_WITH_MPI
  if (active_) MPI_Finalize();
#endif
}

std::string MpiSession::gather(const std::string& text) const {
  if (!active_) return text;
#ifdef GYMSIM_WITH_MPI
  const int length = static_cast<int>(text.size());
  std::vector<int> lengths(static_cast<size_t>(size_)), offsets(static_cast<size_t>(size_));
  MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  int total = 0;
  for (int i = 0; i < size_; ++i) {
    offsets[static_cast<size_t>(i)] = total;
    total += lengths[static_cast<size_t>(i)];
  }
  std::string all(rank_ == 0 ? static_cast<size_t>(total) : 0, '\0');
  MPI_Gatherv(text.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR,
              0, MPI_COMM_WORLD);
  return all;
#else
  return text;
#endif
}

}  // namespace gymsim
