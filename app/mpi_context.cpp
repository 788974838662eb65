#include "app/mpi_context.h"

#include <cstdio>
#include <cstdlib>
#include <span>

#include "core/error.h"
#include "core/interrupt.h"
#include "core/work_share.h"

#ifdef STRAY_HAVE_MPI
#define OMPI_SKIP_MPICXX 1  // the C API only (the C++ bindings are deprecated)
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <thread>
#endif

namespace stray::app {

#ifdef STRAY_HAVE_MPI

namespace {
bool launched_by_mpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", "PMI_RANK"})
    if (std::getenv(name) != nullptr) return true;
  return false;
}

// MPI_Allreduce(MPI_SUM) in place, waiting with MPI_Test so that a Ctrl-C is still seen while
// another rank is slower (the other ranks are then ended by main's MPI_Abort).
void allreduce_sum(std::span<double> values) {
  if (values.empty()) return;
  MPI_Request request;
  MPI_Iallreduce(MPI_IN_PLACE, values.data(), static_cast<int>(values.size()), MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD,
                 &request);
  int finished = 0;
  auto pause = std::chrono::microseconds(20);
  while (true) {
    MPI_Test(&request, &finished, MPI_STATUS_IGNORE);
    if (finished) return;
    throw_if_stopped();
    std::this_thread::sleep_for(pause);
    pause = std::min(pause * 2, std::chrono::microseconds(2000));
  }
}
}  // namespace

MpiContext::MpiContext(int& argc, char**& argv) {
  if (!launched_by_mpi()) return;
  int provided = 0;
  // Only the main thread calls MPI (the TBB workers never do).
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  active_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks_);
  auto* comm = new MPI_Comm;
  MPI_Comm_dup(MPI_COMM_WORLD, comm);
  exit_comm_ = comm;
}

MpiContext::~MpiContext() {
  if (!active_) return;
  auto* comm = static_cast<MPI_Comm*>(exit_comm_);
  MPI_Comm_free(comm);
  delete comm;
  MPI_Finalize();
}

int MpiContext::finish(int exit_code, const std::function<void()>& alone, double failure_wait_s) {
  if (!active_ || ranks_ == 1) return exit_code;
  MPI_Request request;
  MPI_Ibarrier(*static_cast<MPI_Comm*>(exit_comm_), &request);
  const auto start = std::chrono::steady_clock::now();
  int finished = 0;
  while (true) {
    MPI_Test(&request, &finished, MPI_STATUS_IGNORE);
    if (finished) return exit_code;
    if (exit_code != 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > failure_wait_s) {
      if (alone) alone();
      std::fflush(stdout);
      std::fflush(stderr);
      MPI_Abort(MPI_COMM_WORLD, exit_code);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

void MpiContext::install_work_share() const {
  WorkShare share;
  share.rank = rank_;
  share.ranks = ranks_;
  // Chunks stay below 2^31 elements (raytrace/tally_reduce.cpp sends at most 2^20 at once).
  if (ranks_ > 1) share.sum_across_ranks = [](std::span<double> v) {
    STRAY_CHECK(v.size() < (std::size_t{1} << 31));
    allreduce_sum(v);
  };
  set_work_share(std::move(share));
}

void MpiContext::abort(int exit_code) const {
  if (!active_ || ranks_ == 1) return;
  std::fflush(stdout);
  std::fflush(stderr);
  MPI_Abort(MPI_COMM_WORLD, exit_code);
}

bool built_with_mpi() { return true; }

#else  // one process: never any MPI

MpiContext::MpiContext(int&, char**&) {}
MpiContext::~MpiContext() = default;
void MpiContext::install_work_share() const { set_work_share(WorkShare{}); }
int MpiContext::finish(int exit_code, const std::function<void()>&, double) { return exit_code; }
void MpiContext::abort(int) const {}
bool built_with_mpi() { return false; }

#endif

}  // namespace stray::app
