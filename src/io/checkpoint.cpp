// Atomic HDF5 checkpoints and stop signals (see include/talus/io/checkpoint.hpp).
// Covered by the restart tests (tests/cases/*.cmake, bad_input.restart_*).
#include "talus/io/checkpoint.hpp"

#include <petscviewerhdf5.h>

#include <csignal>
#include <cstdio>
#include <fstream>

namespace talus::io {

namespace {

constexpr PetscInt checkpoint_format_version = 1;
volatile std::sig_atomic_t stop_signal_received = 0;

extern "C" void on_stop_signal(int) { stop_signal_received = 1; }

PetscErrorCode write_string(PetscViewer v, const char *name, const std::string &value) {
  PetscFunctionBeginUser;
  PetscCall(PetscViewerHDF5WriteAttribute(v, "/", name, PETSC_STRING, value.c_str()));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode read_string(PetscViewer v, const char *name, std::string *value) {
  char *buffer = nullptr;
  PetscFunctionBeginUser;
  PetscCall(PetscViewerHDF5ReadAttribute(v, "/", name, PETSC_STRING, nullptr, &buffer));
  *value = buffer;
  PetscCall(PetscFree(buffer));
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace

PetscErrorCode write_checkpoint(MPI_Comm comm, const std::string &path,
                                const CheckpointHeader &header,
                                const std::function<PetscErrorCode(PetscViewer)> &body) {
  PetscViewer v;
  PetscMPIInt rank;
  const std::string partial = path + ".partial";
  const PetscInt one = 1;
  PetscFunctionBeginUser;
  PetscCall(PetscViewerHDF5Open(comm, partial.c_str(), FILE_MODE_WRITE, &v));
  PetscCall(PetscViewerHDF5WriteAttribute(v, "/", "talus_checkpoint_version", PETSC_INT,
                                          &checkpoint_format_version));
  PetscCall(write_string(v, "scene", header.scene));
  PetscCall(write_string(v, "signature", header.signature));
  PetscCall(PetscViewerHDF5WriteAttribute(v, "/", "t", PETSC_REAL, &header.t));
  PetscCall(PetscViewerHDF5WriteAttribute(v, "/", "step", PETSC_INT, &header.step));
  PetscCall(PetscViewerHDF5WriteAttribute(v, "/", "snapshot", PETSC_INT, &header.snapshot));
  PetscCall(PetscViewerHDF5WriteAttribute(v, "/", "next_output", PETSC_REAL, &header.next_output));
  PetscCall(PetscViewerHDF5WriteAttribute(v, "/", "ranks", PETSC_INT, &header.ranks));
  PetscCall(body(v));
  // Written last: a file without it was interrupted while being written.
  PetscCall(PetscViewerHDF5WriteAttribute(v, "/", "complete", PETSC_INT, &one));
  PetscCall(PetscViewerDestroy(&v));
  PetscCallMPI(MPI_Barrier(comm));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  int failed = 0;
  if (rank == 0) failed = std::rename(partial.c_str(), path.c_str()) != 0;
  PetscCallMPI(MPI_Bcast(&failed, 1, MPI_INT, 0, comm));
  PetscCheck(!failed, comm, PETSC_ERR_FILE_WRITE, "Could not rename the checkpoint %s to %s",
             partial.c_str(), path.c_str());
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode read_checkpoint(MPI_Comm comm, const std::string &path,
                               const CheckpointHeader &expected, CheckpointHeader *header,
                               const std::function<PetscErrorCode(PetscViewer)> &body) {
  PetscViewer v = nullptr;
  PetscMPIInt rank;
  int readable = 0;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0) {
    std::ifstream in(path, std::ios::binary);
    char signature[8] = {};
    in.read(signature, sizeof signature);
    // Every HDF5 file starts with this 8-byte signature.
    readable = in && std::string(signature, 8) == std::string("\x89HDF\r\n\x1a\n", 8);
  }
  PetscCallMPI(MPI_Bcast(&readable, 1, MPI_INT, 0, comm));
  PetscCheck(readable, comm, PETSC_ERR_FILE_OPEN,
             "The file given by -restart (%s) is missing or is not an HDF5 checkpoint.",
             path.c_str());
  PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, nullptr));
  PetscErrorCode open_error = PetscViewerHDF5Open(comm, path.c_str(), FILE_MODE_READ, &v);
  PetscBool has_version = PETSC_FALSE, has_complete = PETSC_FALSE;
  if (!open_error)
    open_error = PetscViewerHDF5HasAttribute(v, "/", "talus_checkpoint_version", &has_version);
  if (!open_error) open_error = PetscViewerHDF5HasAttribute(v, "/", "complete", &has_complete);
  PetscCall(PetscPopErrorHandler());
  PetscCheck(!open_error && has_version && has_complete, comm, PETSC_ERR_FILE_UNEXPECTED,
             "The file given by -restart (%s) is not a complete Talus checkpoint (truncated, "
             "corrupt, or interrupted while being written); use an earlier checkpoint.",
             path.c_str());
  PetscInt version = 0;
  PetscCall(PetscViewerHDF5ReadAttribute(v, "/", "talus_checkpoint_version", PETSC_INT, nullptr,
                                         &version));
  PetscCheck(version == checkpoint_format_version, comm, PETSC_ERR_FILE_UNEXPECTED,
             "Checkpoint %s has format version %" PetscInt_FMT
             "; this Talus reads version %" PetscInt_FMT ".",
             path.c_str(), version, checkpoint_format_version);
  PetscCall(read_string(v, "scene", &header->scene));
  PetscCall(read_string(v, "signature", &header->signature));
  PetscCheck(header->scene == expected.scene, comm, PETSC_ERR_FILE_UNEXPECTED,
             "Checkpoint %s was written by scene '%s', but this run is scene '%s'.", path.c_str(),
             header->scene.c_str(), expected.scene.c_str());
  PetscCheck(header->signature == expected.signature, comm, PETSC_ERR_FILE_UNEXPECTED,
             "Checkpoint %s belongs to another configuration of scene '%s' (it has [%s], this run "
             "has [%s]); restart with the options that wrote it.",
             path.c_str(), header->scene.c_str(), header->signature.c_str(),
             expected.signature.c_str());
  PetscCall(PetscViewerHDF5ReadAttribute(v, "/", "t", PETSC_REAL, nullptr, &header->t));
  PetscCall(PetscViewerHDF5ReadAttribute(v, "/", "step", PETSC_INT, nullptr, &header->step));
  PetscCall(
      PetscViewerHDF5ReadAttribute(v, "/", "snapshot", PETSC_INT, nullptr, &header->snapshot));
  PetscCall(PetscViewerHDF5ReadAttribute(v, "/", "next_output", PETSC_REAL, nullptr,
                                         &header->next_output));
  PetscCall(PetscViewerHDF5ReadAttribute(v, "/", "ranks", PETSC_INT, nullptr, &header->ranks));
  PetscCall(body(v));
  PetscCall(PetscViewerDestroy(&v));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode checkpoint_time(PetscViewer v, PetscReal *t) {
  PetscFunctionBeginUser;
  PetscCall(PetscViewerHDF5ReadAttribute(v, "/", "t", PETSC_REAL, nullptr, t));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode install_stop_signals() {
  PetscFunctionBeginUser;
  std::signal(SIGTERM, on_stop_signal);
  std::signal(SIGUSR1, on_stop_signal);
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode stop_requested(MPI_Comm comm, bool *stop) {
  int local = stop_signal_received ? 1 : 0, any = 0;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Allreduce(&local, &any, 1, MPI_INT, MPI_MAX, comm));
  *stop = any != 0;
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace talus::io
