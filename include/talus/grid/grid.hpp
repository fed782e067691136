// The fluid grid: a uniform Cartesian box on MAC-staggered PETSc DMDAs, its boundary conditions,
// and ghost updates that fill the layers outside the box from those conditions.
//
// Layout. Pressure, density, viscosity and every scalar live at cell centres on `cell_dm()`
// (dof 1, box stencil of width 2: QUICK reaches two cells upwind). Velocity component d lives on
// the faces normal to axis d, on `face_dm(d)`: its index i along d is the face on the low side of
// cell i (x = x0 + i dx). Along a non-periodic axis the face DMDA has one point more than the cell
// DMDA, owned by the last rank, so the boundary faces 0 and n are ordinary stored unknowns; every
// other ownership range equals the cell DMDA's, so a rank owns the faces of its own cells and the
// three face DMDAs and the cell DMDA share one parallel layout.
//
// Ghosts. Across ranks and periodic sides PETSc fills them (DMGlobalToLocal). Outside a
// non-periodic side (DM_BOUNDARY_GHOSTED) they are filled here from the side's condition:
//   value b fixed on the side (Dirichlet), cell-centred q:  q_-1 = 8/3 b - 2 q_0 + 1/3 q_1
//     (quadratic through the wall value, so the wall shear of a parabolic profile is exact:
//     Poiseuille is reproduced to round-off), q_-2 = 2 b - q_1;
//   zero normal gradient (Neumann):                       q_-1 = q_0, q_-2 = q_1;
//   face-located normal component, wall value on face 0:  u_-m = 2 u_0 - u_m (odd about the wall).
// A periodic axis of one cell (a 2D case: `flat(axis)`) is kept out of PETSc's periodic
// handling, which needs as many cells as the stencil width; its ghosts are copies of the cell.
//
// Options (every side s in xmin, xmax, ymin, ymax, zmin, zmax):
//   -domain_origin x,y,z   lowest corner (m), default 0,0,0
//   -domain_length Lx,Ly,Lz box size (m), > 0, default 1,1,1
//   -grid_cells nx,ny,nz   cells per axis, default 32,32,1; an axis needs >= 4 cells, or exactly
//                          1 cell if it is periodic (2D)
//   -bc_s wall|slip|periodic|inflow|outflow|open, default wall; periodic needs both sides
//   -bc_s_velocity u,v,w   wall velocity (tangential only: the lid) or inflow velocity (m/s)
//   -bc_s_discharge Q, -bc_s_depth h   inflow given as discharge (m^3/s) over the depth h (m)
//                          above the domain bottom (zmin), uniform over that depth, zero above
// Covered by tests/unit/grid_test.cpp and the bad_input.grid_* tests (tests/cases/flow.cmake).
#pragma once
#include <petscdmda.h>

#include <array>
#include <string>
#include <vector>

#include "talus/core/petsc_compat.hpp"

namespace talus::grid {

enum class BoundaryType { wall, slip, periodic, inflow, outflow, open };

const char *to_string(BoundaryType type);

struct Boundary {
  BoundaryType type = BoundaryType::wall;
  std::array<PetscReal, 3> velocity{};  // wall or inflow velocity
  PetscReal discharge = 0.0;            // inflow by discharge (m^3/s) ...
  PetscReal depth = 0.0;                // ... over this depth (m) above zmin; 0 = velocity given
  // Pressure is fixed on outflow and open sides (the atmosphere, or the hydrostatic column of
  // include/talus/flow/fluid.hpp on an outflow); every other side is Neumann.
  bool fixes_pressure() const {
    return type == BoundaryType::outflow || type == BoundaryType::open;
  }
  // Normal velocity on the side is computed by the projection (outflow, open), not given.
  bool free_normal_velocity() const { return fixes_pressure(); }
};

// Sides are numbered 2 * axis + (0 low, 1 high): xmin, xmax, ymin, ymax, zmin, zmax.
inline constexpr int n_sides = 6;
const char *side_name(int side);

// What a ghost fill should assume outside non-periodic sides for a cell-centred scalar.
enum class ScalarBc {
  zero_gradient,  // density, viscosity, eddy viscosity
  pressure        // zero gradient, except phi = 0 on the faces of outflow and open sides
};

using Vec3 = std::array<PetscReal, 3>;
using Velocity = std::array<Vec, 3>;  // one global or local Vec per face DMDA

class Grid {
 public:
  Grid() = default;
  Grid(const Grid &) = delete;
  Grid &operator=(const Grid &) = delete;
  ~Grid();

  // Reads the options above and creates the DMDAs.
  PetscErrorCode setup(MPI_Comm comm);
  // Cells per rank along each axis (what DMDASetOwnershipRanges takes; an empty vector lets
  // PETSc split that axis). Re-creates the DMDAs with these ranges, e.g. the load-balanced ones
  // of parallel::rebalance_grid (include/talus/parallel/balance.hpp). Vectors made earlier keep
  // the old layout: move them (flow::Fluid::repartition, parallel::transfer_field). Covered by
  // tests/mpi/parallel_balance_test.cpp and tests/mpi/parallel_repartition_test.cpp.
  using OwnershipRanges = std::array<std::vector<PetscInt>, 3>;
  PetscErrorCode set_ownership_ranges(const OwnershipRanges &ranges);

  MPI_Comm comm() const { return comm_; }
  DM cell_dm() const { return cell_dm_; }
  DM face_dm(int axis) const { return face_dm_[axis]; }
  const std::array<PetscInt, 3> &cells() const { return cells_; }
  const Vec3 &origin() const { return origin_; }
  const Vec3 &length() const { return length_; }
  const Vec3 &spacing() const { return spacing_; }
  PetscReal cell_volume() const { return spacing_[0] * spacing_[1] * spacing_[2]; }
  const Boundary &boundary(int side) const { return boundary_[side]; }
  bool periodic(int axis) const { return boundary_[2 * axis].type == BoundaryType::periodic; }
  // A periodic axis of one cell: nothing varies along it, terms along it vanish.
  bool flat(int axis) const { return cells_[axis] == 1; }
  // Number of faces of component `axis` along that axis: n, or n + 1 when not periodic.
  PetscInt face_count(int axis) const { return cells_[axis] + (periodic(axis) ? 0 : 1); }
  bool pressure_fixed() const;

  PetscReal cell_centre(int axis, PetscInt index) const {
    return origin_[axis] + (index + 0.5) * spacing_[axis];
  }
  PetscReal face_position(int axis, PetscInt index) const {
    return origin_[axis] + index * spacing_[axis];
  }

  // Sets the given normal velocity on the faces of wall, slip and inflow sides and copies the
  // neighbouring face to outflow/open sides (zero normal gradient), on a global velocity.
  PetscErrorCode set_boundary_faces(const Velocity &global) const;
  // Global -> local with every ghost filled (ranks, periodic images, boundary conditions).
  PetscErrorCode velocity_to_local(const Velocity &global, const Velocity &local) const;
  PetscErrorCode scalar_to_local(Vec global, Vec local, ScalarBc bc) const;
  // Largest |component| that a boundary imposes (the lid speed), per component, for the CFL.
  Vec3 boundary_speed() const;

 private:
  PetscErrorCode read_options();
  PetscErrorCode create_dms();
  // Fills the ghosts of a local velocity outside the non-periodic sides.
  PetscErrorCode fill_velocity_ghosts(const Velocity &local) const;
  PetscReal inflow_normal_velocity(int side, PetscReal z) const;

  MPI_Comm comm_ = MPI_COMM_NULL;
  DM cell_dm_ = nullptr;
  std::array<DM, 3> face_dm_{};
  std::array<PetscInt, 3> cells_{32, 32, 1};
  Vec3 origin_{0, 0, 0};
  Vec3 length_{1, 1, 1};
  Vec3 spacing_{};
  std::array<Boundary, n_sides> boundary_{};
  OwnershipRanges ownership_;  // empty: PETSc decides
};

}  // namespace talus::grid
