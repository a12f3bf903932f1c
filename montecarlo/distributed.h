#pragma once
/// @file
/// The process group of a distributed campaign (doc 04 "Scale"; issue 12 item 3): Open MPI
/// ranks when the binary was built with TRICERT_MPI and launched by mpirun, else this one
/// process. The same binary runs without mpirun (and without MPI at all): MPI is joined only
/// when the launcher's environment says so (OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_RANK),
/// and finalised at exit.

#include <functional>

namespace tricert::montecarlo {

struct ProcessGroup {
  int rank{0};        ///< this process, in [0, size)
  int size{1};
  int local_size{1};  ///< ranks on this machine (they share its cores)
  std::function<void()> barrier;  ///< empty for one process
};

/// True when built with MPI (CMake option TRICERT_MPI).
bool MpiBuilt() noexcept;

/// Joins MPI (once) when built with it and launched by mpirun; else {0, 1}.
ProcessGroup JoinProcessGroup();

/// Ends every rank at once (a rank's error would leave the others at a barrier); no-op
/// without MPI.
[[noreturn]] void AbortProcessGroup(int code);

}  // namespace tricert::montecarlo
