#include "montecarlo/distributed.h"

#include <cstdlib>
#include <mutex>

#ifdef TRICERT_HAVE_MPI
#include <mpi.h>
#endif

namespace tricert::montecarlo {

namespace {

bool LaunchedByMpirun() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMI_SIZE") != nullptr ||
         std::getenv("PMIX_RANK") != nullptr;
}

int EnvInt(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && std::atoi(v) > 0 ? std::atoi(v) : fallback;
}

#ifdef TRICERT_HAVE_MPI
bool joined = false;
void Finalize() {
  int done = 0;
  MPI_Finalized(&done);
  if (!done) MPI_Finalize();
}
#endif

}  // namespace

bool MpiBuilt() noexcept {
#ifdef TRICERT_HAVE_MPI
  return true;
#else
  return false;
#endif
}

ProcessGroup JoinProcessGroup() {
  ProcessGroup g;
#ifdef TRICERT_HAVE_MPI
  static std::once_flag once;
  if (LaunchedByMpirun()) {
    std::call_once(once, [] {
      int provided = 0;
      MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);  // only the main thread calls MPI
      joined = true;
      std::atexit(Finalize);
    });
  }
  if (joined) {
    MPI_Comm_rank(MPI_COMM_WORLD, &g.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &g.size);
    g.local_size = EnvInt("OMPI_COMM_WORLD_LOCAL_SIZE", g.size);
    if (g.size > 1) g.barrier = [] { MPI_Barrier(MPI_COMM_WORLD); };
  }
#else
  (void)LaunchedByMpirun;
  (void)EnvInt;
#endif
  return g;
}

void AbortProcessGroup(int code) {
#ifdef TRICERT_HAVE_MPI
  if (joined) MPI_Abort(MPI_COMM_WORLD, code);
#endif
  std::exit(code);
}

}  // namespace tricert::montecarlo
