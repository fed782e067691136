// The staggered fluid grid and its boundary conditions (see include/talus/grid/grid.hpp).
#include "talus/grid/grid.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "talus/core/log.hpp"
#include "talus/core/options.hpp"

namespace talus::grid {

namespace {

constexpr const char *side_names[n_sides] = {"xmin", "xmax", "ymin", "ymax", "zmin", "zmax"};
constexpr const char axis_names[3] = {'x', 'y', 'z'};
// Cells an axis needs: the stencil reaches two cells (QUICK upwind, two ghost layers).
constexpr PetscInt min_cells = 4;

const std::vector<std::string> &boundary_names() {
  static const std::vector<std::string> names{"wall", "slip", "periodic", "inflow", "outflow",
                                              "open"};
  return names;
}

// Access to a ghosted DMDA array along `axis` at index `n` with the other two indices given in
// (i, j, k) order, whichever two of them are not `axis`.
struct AxisView {
  PetscScalar ***a;
  int axis;
  PetscScalar &operator()(PetscInt n, PetscInt i, PetscInt j, PetscInt k) const {
    switch (axis) {
      case 0: return a[k][j][n];
      case 1: return a[k][n][i];
      default: return a[n][j][i];
    }
  }
};

// How the ghosts outside one side of one axis are filled.
enum class GhostRule {
  dirichlet_quadratic,  // cell-centred, value b on the side; quadratic (velocity)
  dirichlet_linear,     // cell-centred, value b on the side; linear (pressure: matches the matrix)
  neumann,              // cell-centred, zero normal gradient
  odd_about_face,       // face-located normal component stored on the side: u_-m = 2 u_0 - u_m
  copy_flat             // one-cell periodic axis: every ghost is the cell itself
};

// Fills the ghost layers of `axis` (global size M, 2 layers) on side `high` of a local array
// whose ghosted corner is gs and size gm, looping over the whole ghosted extent of the other
// axes (so passes over x, then y, then z leave edges and corners consistent).
void fill_side(PetscScalar ***array, const PetscInt gs[3], const PetscInt gm[3], int axis,
               PetscInt M, bool high, GhostRule rule, PetscReal b) {
  const AxisView q{array, axis};
  const int o1 = axis == 0 ? 1 : 0, o2 = axis == 2 ? 1 : 2;
  const bool touches = high ? gs[axis] + gm[axis] > M : gs[axis] < 0;
  if (!touches) return;
  PetscInt idx[3];
  for (PetscInt s = gs[o2]; s < gs[o2] + gm[o2]; ++s) {
    for (PetscInt r = gs[o1]; r < gs[o1] + gm[o1]; ++r) {
      idx[o1] = r;
      idx[o2] = s;
      for (PetscInt m = 1; m <= 2; ++m) {
        // ghost index g, and the interior index mirrored about the side (cell-centred) or
        // about the boundary face (face-located), and the one beyond it.
        const PetscInt g = high ? M - 1 + m : -m;
        const PetscInt in0 = high ? M - m : m - 1;        // mirror of g about the side
        const PetscInt first = high ? M - 1 : 0;          // first interior cell / boundary face
        const PetscInt second = high ? M - 2 : 1;
        auto at = [&](PetscInt n) -> PetscScalar & { return q(n, idx[0], idx[1], idx[2]); };
        switch (rule) {
          case GhostRule::dirichlet_quadratic:
            at(g) = m == 1 ? 8.0 / 3.0 * b - 2.0 * at(first) + at(second) / 3.0
                           : 2.0 * b - at(second);
            break;
          case GhostRule::dirichlet_linear: at(g) = 2.0 * b - at(in0); break;
          case GhostRule::neumann: at(g) = at(in0); break;
          case GhostRule::odd_about_face: {
            const PetscInt mirror = high ? M - 1 - m : m;
            at(g) = 2.0 * at(first) - at(mirror);
            break;
          }
          case GhostRule::copy_flat: at(g) = at(0); break;
        }
      }
    }
  }
}

PetscErrorCode fill_ghosts(DM dm, Vec local, const std::array<GhostRule, n_sides> &rules,
                           const std::array<PetscReal, n_sides> &values,
                           const std::array<bool, 3> &skip_axis) {
  PetscInt gs[3], gm[3], M[3];
  PetscScalar ***array;
  PetscFunctionBeginUser;
  PetscCall(DMDAGetGhostCorners(dm, &gs[0], &gs[1], &gs[2], &gm[0], &gm[1], &gm[2]));
  PetscCall(DMDAGetInfo(dm, nullptr, &M[0], &M[1], &M[2], nullptr, nullptr, nullptr, nullptr,
                        nullptr, nullptr, nullptr, nullptr, nullptr));
  PetscCall(DMDAVecGetArray(dm, local, &array));
  for (int axis = 0; axis < 3; ++axis) {
    if (skip_axis[axis]) continue;
    for (int high = 0; high < 2; ++high)
      fill_side(array, gs, gm, axis, M[axis], high, rules[2 * axis + high],
                values[2 * axis + high]);
  }
  PetscCall(DMDAVecRestoreArray(dm, local, &array));
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace

const char *to_string(BoundaryType type) {
  return boundary_names()[static_cast<std::size_t>(type)].c_str();
}

const char *side_name(int side) { return side_names[side]; }

Grid::~Grid() {
  for (DM &dm : face_dm_) DMDestroy(&dm);
  DMDestroy(&cell_dm_);
}

bool Grid::pressure_fixed() const {
  return std::any_of(boundary_.begin(), boundary_.end(),
                     [](const Boundary &b) { return b.fixes_pressure(); });
}

PetscErrorCode Grid::set_ownership_ranges(const OwnershipRanges &ranges) {
  PetscFunctionBeginUser;
  for (int axis = 0; axis < 3; ++axis) {
    if (ranges[axis].empty()) continue;
    PetscInt total = 0;
    for (PetscInt n : ranges[axis]) total += n;
    PetscCheck(total == cells_[axis], comm_, PETSC_ERR_ARG_SIZ,
               "Ownership ranges along %c cover %" PetscInt_FMT " cells, the grid has %" PetscInt_FMT,
               axis_names[axis], total, cells_[axis]);
  }
  ownership_ = ranges;
  for (DM &dm : face_dm_) PetscCall(DMDestroy(&dm));
  PetscCall(DMDestroy(&cell_dm_));
  PetscCall(create_dms());
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Grid::setup(MPI_Comm comm) {
  PetscFunctionBeginUser;
  comm_ = comm;
  PetscCall(read_options());
  PetscCall(create_dms());
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Grid::read_options() {
  const PetscReal zero3[3] = {0, 0, 0}, one3[3] = {1, 1, 1};
  const PetscInt cells_default[3] = {32, 32, 1};
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm_, "", "Fluid grid and boundary conditions", "");
  PetscCall(opt::real_list(PetscOptionsObject, "-domain_origin", "Lowest corner of the box (m)",
                           zero3, origin_));
  PetscCall(opt::real_list(PetscOptionsObject, "-domain_length", "Box size Lx,Ly,Lz (m)", one3,
                           length_, opt::Positive));
  PetscCall(opt::integer_list(PetscOptionsObject, "-grid_cells",
                              "Cells nx,ny,nz (>= 4 each, or 1 on a periodic axis for 2D)",
                              cells_default, cells_, 1));
  for (int side = 0; side < n_sides; ++side) {
    Boundary &b = boundary_[side];
    const std::string name = std::string("-bc_") + side_names[side];
    std::string type;
    PetscCall(opt::choice(PetscOptionsObject, name.c_str(), "Boundary condition on this side",
                          boundary_names(), "wall", &type));
    b.type = static_cast<BoundaryType>(
        std::find(boundary_names().begin(), boundary_names().end(), type) -
        boundary_names().begin());
    const std::string velocity = name + "_velocity";
    if (b.type == BoundaryType::wall) {
      PetscCall(opt::real_list(PetscOptionsObject, velocity.c_str(),
                               "Velocity of a moving wall (m/s), tangential only", zero3,
                               b.velocity));
      PetscCheck(b.velocity[side / 2] == 0.0, comm_, PETSC_ERR_USER_INPUT,
                 "Option %s = %g,%g,%g moves the wall through itself: its %c component (normal "
                 "to the %s side) must be 0; use -bc_%s inflow for flow through the side.",
                 velocity.c_str(), (double)b.velocity[0], (double)b.velocity[1],
                 (double)b.velocity[2], axis_names[side / 2], side_names[side],
                 side_names[side]);
    } else if (b.type == BoundaryType::inflow) {
      PetscBool velocity_set = PETSC_FALSE, discharge_set = PETSC_FALSE;
      const std::string discharge = name + "_discharge", depth = name + "_depth";
      PetscCall(opt::real_list(PetscOptionsObject, velocity.c_str(), "Inflow velocity (m/s)",
                               zero3, b.velocity, opt::Any, &velocity_set));
      PetscCall(opt::real(PetscOptionsObject, discharge.c_str(),
                          "Inflow discharge (m^3/s) into the box, instead of a velocity", 0.0,
                          &b.discharge, opt::NonNegative, &discharge_set));
      PetscCheck(!(velocity_set && discharge_set), comm_, PETSC_ERR_USER_INPUT,
                 "Options %s and %s both given: an inflow is set by a velocity or by a "
                 "discharge, not both.",
                 velocity.c_str(), discharge.c_str());
      if (discharge_set) {
        PetscCheck(side / 2 != 2, comm_, PETSC_ERR_USER_INPUT,
                   "Option %s: a discharge over a depth needs a side normal to x or y, not %s.",
                   discharge.c_str(), side_names[side]);
        PetscCall(opt::real(PetscOptionsObject, depth.c_str(),
                            "Depth (m) above zmin over which the discharge enters",
                            length_[2], &b.depth, opt::between(0.0, length_[2])));
        PetscCheck(b.depth > 0, comm_, PETSC_ERR_USER_INPUT,
                   "Option %s = 0: the inflow depth must be > 0 and <= Lz = %g m.", depth.c_str(),
                   (double)length_[2]);
      }
    }
  }
  PetscOptionsEnd();

  for (int axis = 0; axis < 3; ++axis) {
    const bool lo = boundary_[2 * axis].type == BoundaryType::periodic;
    const bool hi = boundary_[2 * axis + 1].type == BoundaryType::periodic;
    PetscCheck(lo == hi, comm_, PETSC_ERR_USER_INPUT,
               "Option -bc_%s = periodic but -bc_%s = %s: periodic boundaries pair the two sides "
               "of an axis; set both -bc_%cmin and -bc_%cmax to periodic, or neither.",
               side_names[2 * axis + (lo ? 0 : 1)], side_names[2 * axis + (lo ? 1 : 0)],
               to_string(boundary_[2 * axis + (lo ? 1 : 0)].type), axis_names[axis],
               axis_names[axis]);
    PetscCheck(cells_[axis] >= min_cells || (cells_[axis] == 1 && lo), comm_,
               PETSC_ERR_USER_INPUT,
               "Option -grid_cells gives %" PetscInt_FMT " cell(s) along %c: the stencil needs at "
               "least %" PetscInt_FMT " cells per axis (or exactly 1 cell on an axis that is "
               "periodic on both sides, for a 2D case).",
               cells_[axis], axis_names[axis], min_cells);
    spacing_[axis] = length_[axis] / cells_[axis];
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Grid::create_dms() {
  DMBoundaryType type[3];
  PetscInt procs[3];
  const PetscInt *ranges[3];
  PetscFunctionBeginUser;
  const PetscInt *given[3] = {nullptr, nullptr, nullptr};
  for (int axis = 0; axis < 3; ++axis) {
    type[axis] = periodic(axis) && !flat(axis) ? DM_BOUNDARY_PERIODIC : DM_BOUNDARY_GHOSTED;
    procs[axis] = flat(axis) ? 1 : PETSC_DECIDE;
    if (!ownership_[axis].empty()) {
      procs[axis] = static_cast<PetscInt>(ownership_[axis].size());
      given[axis] = ownership_[axis].data();
    }
  }
  PetscCall(DMDACreate3d(comm_, type[0], type[1], type[2], DMDA_STENCIL_BOX, cells_[0], cells_[1],
                         cells_[2], procs[0], procs[1], procs[2], 1, 2, given[0], given[1], given[2],
                         &cell_dm_));
  PetscCall(DMSetUp(cell_dm_));
  PetscCall(DMDASetUniformCoordinates(cell_dm_, origin_[0] + 0.5 * spacing_[0],
                                      origin_[0] + length_[0] - 0.5 * spacing_[0],
                                      origin_[1] + 0.5 * spacing_[1],
                                      origin_[1] + length_[1] - 0.5 * spacing_[1],
                                      origin_[2] + 0.5 * spacing_[2],
                                      origin_[2] + length_[2] - 0.5 * spacing_[2]));
  // A flat axis is not coarsened by geometric multigrid.
  PetscCall(DMDASetRefinementFactor(cell_dm_, flat(0) ? 1 : 2, flat(1) ? 1 : 2,
                                    flat(2) ? 1 : 2));
  PetscCall(DMDAGetInfo(cell_dm_, nullptr, nullptr, nullptr, nullptr, &procs[0], &procs[1],
                        &procs[2], nullptr, nullptr, nullptr, nullptr, nullptr, nullptr));
  PetscCall(DMDAGetOwnershipRanges(cell_dm_, &ranges[0], &ranges[1], &ranges[2]));
  for (int axis = 0; axis < 3; ++axis) {
    PetscCheck(std::all_of(ranges[axis], ranges[axis] + procs[axis],
                           [](PetscInt n) { return n >= 2; }) ||
                   flat(axis),
               comm_, PETSC_ERR_USER_INPUT,
               "Option -grid_cells gives %" PetscInt_FMT " cells along %c, split over %" PetscInt_FMT
               " ranks: every rank needs at least 2 cells along each axis; use fewer ranks or "
               "more cells.",
               cells_[axis], axis_names[axis], procs[axis]);
  }
  for (int d = 0; d < 3; ++d) {
    std::array<std::vector<PetscInt>, 3> owned;
    PetscInt size[3];
    for (int axis = 0; axis < 3; ++axis) {
      owned[axis].assign(ranges[axis], ranges[axis] + procs[axis]);
      size[axis] = cells_[axis];
    }
    size[d] = face_count(d);
    owned[d].back() += size[d] - cells_[d];
    PetscCall(DMDACreate3d(comm_, type[0], type[1], type[2], DMDA_STENCIL_BOX, size[0], size[1],
                           size[2], procs[0], procs[1], procs[2], 1, 2, owned[0].data(),
                           owned[1].data(), owned[2].data(), &face_dm_[d]));
    PetscCall(DMSetUp(face_dm_[d]));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscReal Grid::inflow_normal_velocity(int side, PetscReal z) const {
  const Boundary &b = boundary_[side];
  const int axis = side / 2;
  if (b.depth == 0.0) return b.velocity[axis];
  if (z > origin_[2] + b.depth) return 0.0;
  const PetscReal width = length_[axis == 0 ? 1 : 0];
  const PetscReal speed = b.discharge / (width * b.depth);
  return side % 2 == 0 ? speed : -speed;  // into the box
}

PetscErrorCode Grid::set_boundary_faces(const Velocity &global) const {
  PetscFunctionBeginUser;
  for (int d = 0; d < 3; ++d) {
    if (periodic(d)) continue;
    PetscInt s[3], m[3];
    PetscScalar ***u;
    PetscCall(DMDAGetCorners(face_dm_[d], &s[0], &s[1], &s[2], &m[0], &m[1], &m[2]));
    PetscCall(DMDAVecGetArray(face_dm_[d], global[d], &u));
    const AxisView view{u, d};
    const int o1 = d == 0 ? 1 : 0, o2 = d == 2 ? 1 : 2;
    for (int high = 0; high < 2; ++high) {
      const int side = 2 * d + high;
      const PetscInt face = high ? cells_[d] : 0, neighbour = high ? cells_[d] - 1 : 1;
      if (face < s[d] || face >= s[d] + m[d]) continue;
      const Boundary &b = boundary_[side];
      PetscInt idx[3];
      for (PetscInt c = s[o2]; c < s[o2] + m[o2]; ++c) {
        for (PetscInt r = s[o1]; r < s[o1] + m[o1]; ++r) {
          idx[o1] = r;
          idx[o2] = c;
          PetscScalar &value = view(face, idx[0], idx[1], idx[2]);
          if (b.free_normal_velocity())
            value = view(neighbour, idx[0], idx[1], idx[2]);
          else if (b.type == BoundaryType::inflow)
            value = inflow_normal_velocity(side, cell_centre(2, idx[2]));
          else
            value = 0.0;  // wall and slip: no flow through the side
        }
      }
    }
    PetscCall(DMDAVecRestoreArray(face_dm_[d], global[d], &u));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Grid::velocity_to_local(const Velocity &global, const Velocity &local) const {
  PetscFunctionBeginUser;
  for (int d = 0; d < 3; ++d) {
    PetscCall(DMGlobalToLocalBegin(face_dm_[d], global[d], INSERT_VALUES, local[d]));
    PetscCall(DMGlobalToLocalEnd(face_dm_[d], global[d], INSERT_VALUES, local[d]));
  }
  PetscCall(fill_velocity_ghosts(local));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Grid::fill_velocity_ghosts(const Velocity &local) const {
  PetscFunctionBeginUser;
  for (int c = 0; c < 3; ++c) {
    std::array<GhostRule, n_sides> rules{};
    std::array<PetscReal, n_sides> values{};
    std::array<bool, 3> skip{};
    for (int side = 0; side < n_sides; ++side) {
      const int axis = side / 2;
      const Boundary &b = boundary_[side];
      skip[axis] = periodic(axis) && !flat(axis);
      if (flat(axis)) {
        rules[side] = GhostRule::copy_flat;
      } else if (axis == c) {
        rules[side] = GhostRule::odd_about_face;
      } else if (b.type == BoundaryType::wall || b.type == BoundaryType::inflow) {
        rules[side] = GhostRule::dirichlet_quadratic;
        values[side] = b.velocity[c];  // zero for an inflow given by discharge
      } else {
        rules[side] = GhostRule::neumann;  // slip, outflow, open
      }
    }
    PetscCall(fill_ghosts(face_dm_[c], local[c], rules, values, skip));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Grid::scalar_to_local(Vec global, Vec local, ScalarBc bc) const {
  std::array<GhostRule, n_sides> rules{};
  std::array<PetscReal, n_sides> values{};
  std::array<bool, 3> skip{};
  PetscFunctionBeginUser;
  PetscCall(DMGlobalToLocalBegin(cell_dm_, global, INSERT_VALUES, local));
  PetscCall(DMGlobalToLocalEnd(cell_dm_, global, INSERT_VALUES, local));
  for (int side = 0; side < n_sides; ++side) {
    const int axis = side / 2;
    skip[axis] = periodic(axis) && !flat(axis);
    if (flat(axis))
      rules[side] = GhostRule::copy_flat;
    else if (bc == ScalarBc::pressure && boundary_[side].fixes_pressure())
      rules[side] = GhostRule::dirichlet_linear;
    else
      rules[side] = GhostRule::neumann;
  }
  PetscCall(fill_ghosts(cell_dm_, local, rules, values, skip));
  PetscFunctionReturn(PETSC_SUCCESS);
}

Vec3 Grid::boundary_speed() const {
  Vec3 speed{0, 0, 0};
  for (const Boundary &b : boundary_) {
    for (int c = 0; c < 3; ++c) speed[c] = std::max(speed[c], std::abs(b.velocity[c]));
  }
  for (int side = 0; side < n_sides; ++side) {
    const Boundary &b = boundary_[side];
    if (b.type == BoundaryType::inflow && b.depth > 0)
      speed[side / 2] =
          std::max(speed[side / 2], std::abs(inflow_normal_velocity(side, origin_[2])));
  }
  return speed;
}

}  // namespace talus::grid
