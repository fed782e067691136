// Helpers for the flow tests: options set for the lifetime of a scope, and a fluid on a grid
// built from such options.
#pragma once
#include <petscsys.h>

#include <functional>
#include <initializer_list>
#include <utility>
#include <vector>

#include "talus/flow/fluid.hpp"
#include "talus/grid/grid.hpp"

namespace talus::test {

// Sets options for the lifetime of the object.
class ScopedOptions {
 public:
  ScopedOptions(std::initializer_list<std::pair<const char *, const char *>> options)
      : options_(options) {
    for (const auto &[name, value] : options_) PetscOptionsSetValue(nullptr, name, value);
  }
  ~ScopedOptions() {
    for (const auto &[name, value] : options_) PetscOptionsClearValue(nullptr, name);
  }
  ScopedOptions(const ScopedOptions &) = delete;
  ScopedOptions &operator=(const ScopedOptions &) = delete;

 private:
  std::vector<std::pair<const char *, const char *>> options_;
};

// A grid and a fluid on it, set up from the current options on `comm` (not yet initialized).
struct FluidOnGrid {
  grid::Grid grid;
  flow::Fluid fluid;
  PetscErrorCode setup(MPI_Comm comm) {
    PetscFunctionBeginUser;
    PetscCall(grid.setup(comm));
    PetscCall(fluid.setup(grid));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
};

}  // namespace talus::test
