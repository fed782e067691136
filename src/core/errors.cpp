// User-facing error reporting (see include/talus/core/errors.hpp).
#include "talus/core/errors.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>

namespace talus {

namespace {

// Errors whose message is a sentence for the user: bad input, and a solve that did not converge
// (talus's messages for those name the step, the reason and the options to change; PETSc's own
// say which solver and why). Any other code is a bug and keeps PETSc's traceback.
bool is_user_facing(PetscErrorCode n) {
  return n == PETSC_ERR_USER_INPUT || n == PETSC_ERR_ARG_OUTOFRANGE || n == PETSC_ERR_FILE_OPEN ||
         n == PETSC_ERR_FILE_READ || n == PETSC_ERR_FILE_UNEXPECTED || n == PETSC_ERR_ARG_WRONG ||
         n == PETSC_ERR_NOT_CONVERGED;
}

PetscErrorCode talus_error_handler(MPI_Comm comm, int line, const char *func, const char *file,
                                   PetscErrorCode n, PetscErrorType p, const char *mess,
                                   void *ctx) {
  PetscMPIInt comm_size = 1, world_size = 1, rank = 0;
  MPI_Comm_size(comm, &comm_size);
  MPI_Comm_size(PETSC_COMM_WORLD, &world_size);
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  const bool local = comm_size < world_size;
  if (is_user_facing(n)) {
    if (p == PETSC_ERROR_INITIAL && (local || rank == 0)) {
      std::fprintf(stderr, "talus: error: %s\n", mess ? mess : "(no message)");
      std::fflush(stderr);
    }
  } else {
    PetscTraceBackErrorHandler(comm, line, func, file, n, p, mess, ctx);
  }
  // Only some ranks saw this error: the others would wait in the next collective call.
  if (local && p == PETSC_ERROR_INITIAL) MPI_Abort(PETSC_COMM_WORLD, static_cast<int>(n));
  return n;
}

}  // namespace

PetscErrorCode install_error_handler() {
  PetscFunctionBeginUser;
  PetscCall(PetscPushErrorHandler(talus_error_handler, nullptr));
  PetscFunctionReturn(PETSC_SUCCESS);
}

bool options_files_readable(int argc, char **argv) {
  const char *rank = std::getenv("OMPI_COMM_WORLD_RANK");
  const bool speaker = !rank || std::strcmp(rank, "0") == 0;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "-options_file") != 0) continue;
    if (i + 1 >= argc) {
      if (speaker) std::fprintf(stderr, "talus: error: -options_file needs a file name\n");
      return false;
    }
    std::ifstream in(argv[i + 1]);
    if (!in) {
      if (speaker)
        std::fprintf(stderr,
                     "talus: error: cannot read the options file '%s' given by -options_file "
                     "(check the path; cases are under cases/<scene>/)\n",
                     argv[i + 1]);
      return false;
    }
  }
  return true;
}

}  // namespace talus
