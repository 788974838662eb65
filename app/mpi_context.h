#pragma once
// The MPI job this process belongs to (the only file that includes mpi.h: app/mpi_context.cpp).
// Built with -DSTRAY_MPI=ON (defines STRAY_HAVE_MPI); otherwise, or when the process was not
// started by a launcher (mpirun/srun: OMPI_COMM_WORLD_SIZE, PMIX_RANK or PMI_SIZE in the
// environment), it is one rank of one and MPI is never touched, so a plain `stray ...` behaves as
// without MPI. MPI_Finalize runs in the destructor.
#include <functional>

namespace stray::app {

class MpiContext {
 public:
  MpiContext(int& argc, char**& argv);
  ~MpiContext();
  MpiContext(const MpiContext&) = delete;
  MpiContext& operator=(const MpiContext&) = delete;

  int rank() const { return rank_; }
  int ranks() const { return ranks_; }
  bool active() const { return active_; }
  // Install this job as the process-wide core/work_share.h (sum_across_ranks = MPI_Allreduce).
  void install_work_share() const;
  // The end of this rank's run with `exit_code`. Every rank meets the others in a barrier (on a
  // communicator of its own, so it cannot be confused with an estimator's collective). After a
  // failure (exit_code != 0) a rank waits at most `failure_wait_s` there: when another rank still
  // waits in a collective for this one (an error on one rank only, a signal that reached one rank),
  // the whole job is ended with MPI_Abort(exit_code) instead of hanging, after `alone` was called
  // (to print this rank's message). Returns exit_code.
  int finish(int exit_code, const std::function<void()>& alone = {}, double failure_wait_s = 2.0);
  // End every rank of the job at once (internal errors). Returns only without MPI.
  void abort(int exit_code) const;

 private:
  int rank_ = 0;
  int ranks_ = 1;
  bool active_ = false;
  void* exit_comm_ = nullptr;  // MPI_Comm of the exit barrier (opaque here)
};

// Whether this executable was built with MPI support.
bool built_with_mpi();

}  // namespace stray::app
