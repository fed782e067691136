// Checkpoint files: HDF5 written to a temporary name and renamed only when complete, so an
// interrupted write never destroys the last good checkpoint; on reading, a file that is not a
// complete Talus checkpoint of the same scene and configuration is refused with a message.
// Signals: SIGTERM and SIGUSR1 (what batch systems send before the time limit) set a flag the
// driver polls once per step, collectively.
#pragma once
#include <petscsys.h>
#include <petscviewer.h>

#include <functional>
#include <string>

#include "talus/core/petsc_compat.hpp"

namespace talus::io {

// Header of every checkpoint; the driver's own state travels with it.
struct CheckpointHeader {
  std::string scene;
  std::string signature;
  PetscReal t = 0.0;
  PetscInt step = 0;
  PetscInt snapshot = 0;
  PetscReal next_output = 0.0;
  PetscInt ranks = 1;
};

// Writes `path` atomically: `body` fills the open viewer after the header is written.
PetscErrorCode write_checkpoint(MPI_Comm comm, const std::string &path,
                                const CheckpointHeader &header,
                                const std::function<PetscErrorCode(PetscViewer)> &body);

// Opens `path`, checks that it is a complete checkpoint of `expected.scene` with
// `expected.signature`, fills `header` and calls `body` with the open viewer.
PetscErrorCode read_checkpoint(MPI_Comm comm, const std::string &path,
                               const CheckpointHeader &expected, CheckpointHeader *header,
                               const std::function<PetscErrorCode(PetscViewer)> &body);

// The simulated time of the checkpoint open in `hdf5` (for a scene's load_checkpoint, which
// resumes its CSV files there: CsvWriter::resume).
PetscErrorCode checkpoint_time(PetscViewer hdf5, PetscReal *t);

// Installs the SIGTERM/SIGUSR1 handlers; `stop_requested` is true on every rank once any rank
// received one (one MPI_Allreduce per call).
PetscErrorCode install_stop_signals();
PetscErrorCode stop_requested(MPI_Comm comm, bool *stop);

}  // namespace talus::io
