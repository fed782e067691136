// Where the coupling's cell fields live: the fluid grid's cell-centred DMDA (one value per cell,
// box stencil, ghost width >= 1) and the uniform geometry that places a point in a cell.
//
// The coupling does not own the grid: it is handed the cell DMDA of talus::grid::Grid (or, in
// tests, any DMDA of that layout) with the box's origin and cell size. Periodic axes are read
// from the DMDA. An axis of one cell (a 2D case) is "flat": every point is in its only cell.
//
// Point location, the one place where a position becomes a cell index:
//   i = floor((x - x0) / h) along each axis;
//   non-periodic axis: i clamped to [0, n - 1], so the part of a sphere overlapping a wall is
//     counted in the wall's cell rather than lost (the solid volume is conserved);
//   periodic axis: i may be -w .. n + w - 1 (a ghost cell of the rank owning the edge), and
//     DMLocalToGlobal(ADD_VALUES) folds it onto its periodic image.
// A point outside this rank's ghosted box is an error: a sphere reaching more than the ghost
// width from its owner's subdomain (particles larger than about a cell; see regime.hpp).
//
// Covered by tests/unit/coupling_void_fraction_test.cpp and tests/mpi/coupling_rank_test.cpp.
#pragma once
#include <petscdmda.h>

#include <Eigen/Core>
#include <array>
#include <type_traits>

#include "talus/core/petsc_compat.hpp"

namespace talus::coupling {

using Vec3 = Eigen::Vector3d;

struct CellLayout {
  DM dm = nullptr;  // cell DMDA, dof 1, not owned
  std::array<PetscReal, 3> origin{};
  std::array<PetscReal, 3> spacing{};
  std::array<PetscInt, 3> cells{};
  std::array<bool, 3> periodic{};
  std::array<PetscInt, 3> ghost_start{}, ghost_size{};  // this rank's ghosted box
  std::array<PetscInt, 3> owned_start{}, owned_size{};  // this rank's owned cells

  // Reads cells, periodicity and this rank's boxes from `cell_dm`.
  static PetscErrorCode create(DM cell_dm, const std::array<PetscReal, 3> &origin,
                               const std::array<PetscReal, 3> &spacing, CellLayout *layout);

  PetscReal cell_volume() const { return spacing[0] * spacing[1] * spacing[2]; }
  PetscReal smallest_spacing() const;
  bool flat(int axis) const { return cells[axis] == 1; }
  PetscReal centre(int axis, PetscInt i) const { return origin[axis] + (i + 0.5) * spacing[axis]; }

  // Cell index of point x along `axis`, following the rules above (no range check).
  PetscInt index(int axis, PetscReal x) const;
  // Is cell (i, j, k) inside this rank's ghosted box?
  bool in_ghosted_box(PetscInt i, PetscInt j, PetscInt k) const {
    return i >= ghost_start[0] && i < ghost_start[0] + ghost_size[0] && j >= ghost_start[1] &&
           j < ghost_start[1] + ghost_size[1] && k >= ghost_start[2] &&
           k < ghost_start[2] + ghost_size[2];
  }
  // Does this rank own the cell containing x (the rule parallel ownership uses)?
  bool owns_point(const Vec3 &x) const;

  // Calls f(i, j, k) for each cell this rank owns, k outermost (the DMDA's storage order). f
  // returns void or PetscErrorCode; an error stops the walk and is passed on.
  template <class F>
  PetscErrorCode for_each_owned(F &&f) const {
    PetscFunctionBeginUser;
    const auto &s = owned_start;
    const auto &z = owned_size;
    for (PetscInt k = s[2]; k < s[2] + z[2]; ++k)
      for (PetscInt j = s[1]; j < s[1] + z[1]; ++j)
        for (PetscInt i = s[0]; i < s[0] + z[0]; ++i) {
          if constexpr (std::is_void_v<std::invoke_result_t<F &, PetscInt, PetscInt, PetscInt>>)
            f(i, j, k);
          else
            PetscCall(f(i, j, k));
        }
    PetscFunctionReturn(PETSC_SUCCESS);
  }
};

}  // namespace talus::coupling
