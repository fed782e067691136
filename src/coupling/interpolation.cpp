// Fluid fields at particles: see include/talus/coupling/interpolation.hpp.
#include "talus/coupling/interpolation.hpp"

#include <algorithm>
#include <cmath>

namespace talus::coupling {

const std::vector<std::string> &interpolation_names() {
  static const std::vector<std::string> names{"trilinear", "kernel"};
  return names;
}

namespace {

// Lower bracket index and weight of the upper one along `axis` for a cell-centred field.
void bracket(const CellLayout &layout, int axis, PetscReal x, PetscInt *lower, PetscReal *t) {
  if (layout.flat(axis)) {
    *lower = 0, *t = 0.0;
    return;
  }
  PetscReal s = (x - layout.origin[axis]) / layout.spacing[axis] - 0.5;  // in cell-centre units
  if (!layout.periodic[axis]) s = std::clamp<PetscReal>(s, 0.0, layout.cells[axis] - 1.0);
  PetscInt i = static_cast<PetscInt>(std::floor(s));
  if (!layout.periodic[axis] && i == layout.cells[axis] - 1) i = std::max<PetscInt>(i - 1, 0);
  *lower = i;
  *t = layout.cells[axis] == 1 ? 0.0 : s - i;
}

}  // namespace

PetscErrorCode interpolate_trilinear(const CellLayout &layout, Vec local, PetscInt ncomp,
                                     std::span<const Vec3> positions, std::span<PetscReal> out) {
  PetscFunctionBeginUser;
  PetscCheck(out.size() == positions.size() * static_cast<std::size_t>(ncomp), PETSC_COMM_SELF,
             PETSC_ERR_ARG_SIZ, "interpolate_trilinear: output of the wrong size");
  DM dm;
  PetscScalar ****a;
  PetscCall(VecGetDM(local, &dm));
  PetscCall(DMDAVecGetArrayDOFRead(dm, local, &a));
  for (std::size_t p = 0; p < positions.size(); ++p) {
    PetscInt lo[3];
    PetscReal t[3];
    for (int d = 0; d < 3; ++d) bracket(layout, d, positions[p][d], &lo[d], &t[d]);
    const PetscInt hi[3] = {layout.flat(0) ? lo[0] : lo[0] + 1, layout.flat(1) ? lo[1] : lo[1] + 1,
                            layout.flat(2) ? lo[2] : lo[2] + 1};
    PetscCheck(
        layout.in_ghosted_box(lo[0], lo[1], lo[2]) && layout.in_ghosted_box(hi[0], hi[1], hi[2]),
        PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
        "A particle at (%g, %g, %g) is outside this rank's ghosted cells: it should have "
        "migrated to its owner",
        (double)positions[p][0], (double)positions[p][1], (double)positions[p][2]);
    for (PetscInt c = 0; c < ncomp; ++c) {
      PetscReal v = 0.0;
      for (int corner = 0; corner < 8; ++corner) {
        const int bx = corner & 1, by = (corner >> 1) & 1, bz = (corner >> 2) & 1;
        const PetscReal w =
            (bx ? t[0] : 1 - t[0]) * (by ? t[1] : 1 - t[1]) * (bz ? t[2] : 1 - t[2]);
        if (w == 0.0) continue;
        v += w * a[bz ? hi[2] : lo[2]][by ? hi[1] : lo[1]][bx ? hi[0] : lo[0]][c];
      }
      out[p * ncomp + c] = v;
    }
  }
  PetscCall(DMDAVecRestoreArrayDOFRead(dm, local, &a));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode cell_pressure_gradient(const CellLayout &layout, Vec pressure_local,
                                      Vec fluid_fraction_local, Vec source_local, Vec gradient) {
  PetscFunctionBeginUser;
  PetscCheck(!source_local || fluid_fraction_local, PETSC_COMM_SELF, PETSC_ERR_ARG_NULL,
             "cell_pressure_gradient: the momentum source needs the fluid fraction it is per "
             "unit fluid volume of");
  DM vdm;
  PetscScalar ***p, ***eps = nullptr, ****S = nullptr, ****g;
  PetscCall(VecGetDM(gradient, &vdm));
  PetscCall(DMDAVecGetArrayRead(layout.dm, pressure_local, &p));
  if (source_local) {
    PetscCall(DMDAVecGetArrayRead(layout.dm, fluid_fraction_local, &eps));
    PetscCall(DMDAVecGetArrayDOFRead(vdm, source_local, &S));
  }
  PetscCall(DMDAVecGetArrayDOF(vdm, gradient, &g));
  PetscCall(layout.for_each_owned([&](PetscInt i, PetscInt j, PetscInt k) {
    const PetscInt idx[3] = {i, j, k};
    for (int d = 0; d < 3; ++d) {
      if (layout.flat(d)) {
        g[k][j][i][d] = 0.0;
        continue;
      }
      const PetscInt e[3] = {d == 0, d == 1, d == 2};
      // The pressure and X = S_d / eps of the cell m steps along d.
      auto pressure = [&](int m) { return p[k + m * e[2]][j + m * e[1]][i + m * e[0]]; };
      auto exchange = [&](int m) -> PetscReal {
        if (!S) return 0.0;
        const PetscInt a = i + m * e[0], b = j + m * e[1], c = k + m * e[2];
        return S[c][b][a][d] / eps[c][b][a];
      };
      // Half cell on side m = -1, +1: (p_f - p_i) / (m h / 2), p_f from the face's balance.
      const PetscReal h = layout.spacing[d];
      auto half_cell = [&](int m) {
        const PetscReal face =
            0.5 * (pressure(m) - pressure(0)) + m * 0.25 * h * (exchange(0) - exchange(m));
        return face / (m * 0.5 * h);
      };
      const bool wall_lo = !layout.periodic[d] && idx[d] == 0;
      const bool wall_hi = !layout.periodic[d] && idx[d] == layout.cells[d] - 1;
      g[k][j][i][d] = wall_lo   ? half_cell(1)
                      : wall_hi ? half_cell(-1)
                                : 0.5 * (half_cell(-1) + half_cell(1));
    }
  }));
  PetscCall(DMDAVecRestoreArrayRead(layout.dm, pressure_local, &p));
  if (source_local) {
    PetscCall(DMDAVecRestoreArrayRead(layout.dm, fluid_fraction_local, &eps));
    PetscCall(DMDAVecRestoreArrayDOFRead(vdm, source_local, &S));
  }
  PetscCall(DMDAVecRestoreArrayDOF(vdm, gradient, &g));
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace talus::coupling
