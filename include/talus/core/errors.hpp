// How Talus reports errors to a user. A bad input (PETSC_ERR_USER_INPUT and friends) or a solve
// that did not converge (PETSC_ERR_NOT_CONVERGED) is printed once, as the sentence that names
// the option and what would be valid, without PETSc's configure banner; other errors keep
// PETSc's traceback (tests: bad_input.*, bad_input.pressure_not_converged). An error raised on one rank only
// (a lost particle, a NaN in one subdomain) aborts all ranks so none waits forever.
#pragma once
#include <petscsys.h>

#include "talus/core/petsc_compat.hpp"

namespace talus {

PetscErrorCode install_error_handler();

// Checks, before PETSc starts, that every -options_file in argv can be read, so a wrong path is
// reported as such. Returns false (after printing why) if one cannot.
bool options_files_readable(int argc, char **argv);

}  // namespace talus
