// Particle kernel and solid fraction: see include/talus/coupling/void_fraction.hpp.
#include "talus/coupling/void_fraction.hpp"

#include <algorithm>
#include <cmath>

#include "talus/core/log.hpp"
#include "talus/core/options.hpp"

namespace talus::coupling {

const std::vector<std::string> &void_fraction_method_names() {
  static const std::vector<std::string> names{"centre", "divided"};
  return names;
}

const std::vector<std::string> &point_assignment_names() {
  static const std::vector<std::string> names{"cell", "linear"};
  return names;
}

namespace {

// The cells a point is given to along one axis and their weights: its own cell (`cell`), or
// the two cell centres around it (`linear`, clamped to the first/last centre next to a
// non-periodic side; on a periodic axis the indices may be ghosts: -1 or n).
struct AxisShare {
  PetscInt index[2];
  PetscReal weight[2];
  int count;
};

AxisShare axis_share(const CellLayout &layout, PointAssignment assignment, int axis, PetscReal x) {
  if (assignment == PointAssignment::cell || layout.flat(axis))
    return {{layout.index(axis, x), 0}, {1.0, 0.0}, 1};
  PetscReal s = (x - layout.origin[axis]) / layout.spacing[axis] - 0.5;  // cell-centre units
  if (!layout.periodic[axis]) s = std::clamp<PetscReal>(s, 0.0, layout.cells[axis] - 1.0);
  const auto lo = static_cast<PetscInt>(std::floor(s));
  const PetscReal t = s - lo;
  if (t == 0.0) return {{lo, 0}, {1.0, 0.0}, 1};  // also the last centre of a wall-bounded axis
  return {{lo, lo + 1}, {1.0 - t, t}, 2};
}

}  // namespace

PetscErrorCode ParticleKernel::set_from_options(MPI_Comm comm) {
  PetscFunctionBeginUser;
  std::string name, assignment;
  PetscInt shells = shells_, bands = bands_;
  PetscOptionsBegin(comm, "", "Fluid volume fraction of the unresolved coupling", "");
  PetscCall(opt::choice(PetscOptionsObject, "-coupling_void_fraction",
                        "How a sphere's volume is given to cells: the cell of its centre, or "
                        "divided into equal-volume pieces",
                        void_fraction_method_names(), "divided", &name));
  PetscCall(opt::integer(PetscOptionsObject, "-coupling_void_fraction_shells",
                         "Equal-volume radial shells of the divided method", 2, &shells, 1, 64));
  PetscCall(opt::integer(PetscOptionsObject, "-coupling_void_fraction_bands",
                         "Polar bands per shell of the divided method (2 B sectors each)", 4,
                         &bands, 1, 64));
  PetscCall(opt::choice(PetscOptionsObject, "-coupling_void_fraction_assignment",
                        "How each point's volume is given to cells: the cell holding it, or "
                        "linear (cloud-in-cell over the 8 nearest cell centres: continuous in "
                        "time, no pressure pulses from points crossing faces)",
                        point_assignment_names(), "cell", &assignment));
  PetscOptionsEnd();
  configure(name == "centre" ? VoidFractionMethod::centre : VoidFractionMethod::divided, shells,
            bands, assignment == "linear" ? PointAssignment::linear : PointAssignment::cell);
  PetscFunctionReturn(PETSC_SUCCESS);
}

void ParticleKernel::configure(VoidFractionMethod method, PetscInt shells, PetscInt bands,
                               PointAssignment assignment) {
  method_ = method;
  assignment_ = assignment;
  shells_ = shells;
  bands_ = bands;
  offsets_.clear();
  if (method == VoidFractionMethod::centre) {
    offsets_.push_back(Vec3::Zero());
    weight_ = 1.0;
    return;
  }
  const PetscInt sectors = 2 * bands;
  for (PetscInt s = 0; s < shells; ++s) {
    // Volume-median radius of the shell between (s/S)^(1/3) and ((s+1)/S)^(1/3).
    const PetscReal r = std::cbrt((s + 0.5) / shells);
    const PetscReal turn = (s % 2) ? 0.5 : 0.0;
    for (PetscInt b = 0; b < bands; ++b) {
      const PetscReal cos_theta = 1.0 - (2.0 * b + 1.0) / bands;  // middle of an equal-area band
      const PetscReal sin_theta = std::sqrt(1.0 - cos_theta * cos_theta);
      for (PetscInt a = 0; a < sectors; ++a) {
        const PetscReal phi = 2.0 * PETSC_PI * (a + 0.5 + turn) / sectors;
        offsets_.emplace_back(r * sin_theta * std::cos(phi), r * sin_theta * std::sin(phi),
                              r * cos_theta);
      }
    }
  }
  weight_ = 1.0 / static_cast<PetscReal>(offsets_.size());
}

// Calls f(p, i, j, k, w) for every point of every sphere and every cell (i, j, k) it is
// assigned to with weight w (the point weight times the assignment's), after checking the cell
// is in this rank's ghosted box.
template <class F>
PetscErrorCode ParticleKernel::for_each_point(const CellLayout &layout,
                                              std::span<const Vec3> centres,
                                              std::span<const PetscReal> radii, F &&f) const {
  PetscFunctionBeginUser;
  PetscCheck(centres.size() == radii.size(), PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ,
             "centres and radii differ in length");
  for (std::size_t p = 0; p < centres.size(); ++p) {
    for (const Vec3 &o : offsets_) {
      const Vec3 x = centres[p] + radii[p] * o;
      AxisShare share[3];
      for (int d = 0; d < 3; ++d) share[d] = axis_share(layout, assignment_, d, x[d]);
      for (int a = 0; a < share[0].count; ++a)
        for (int b = 0; b < share[1].count; ++b)
          for (int c = 0; c < share[2].count; ++c) {
            const PetscInt i = share[0].index[a], j = share[1].index[b], k = share[2].index[c];
            PetscCheck(layout.in_ghosted_box(i, j, k), PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
                       "A sphere of radius %g at (%g, %g, %g) reaches cell (%" PetscInt_FMT
                       ", %" PetscInt_FMT ", %" PetscInt_FMT
                       "), beyond this rank's ghost cells: the sphere is too large for cells of "
                       "%g m (the unresolved coupling needs particles no larger than about a "
                       "cell), or it lies outside its owner's subdomain",
                       (double)radii[p], (double)centres[p][0], (double)centres[p][1],
                       (double)centres[p][2], i, j, k, (double)layout.smallest_spacing());
            f(p, i, j, k,
              weight_ * share[0].weight[a] * share[1].weight[b] * share[2].weight[c]);
          }
    }
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode ParticleKernel::deposit(const CellLayout &layout, std::span<const Vec3> centres,
                                       std::span<const PetscReal> radii,
                                       std::span<const PetscReal> values, PetscInt ncomp,
                                       Vec local) const {
  PetscFunctionBeginUser;
  PetscCheck(values.size() == centres.size() * static_cast<std::size_t>(ncomp), PETSC_COMM_SELF,
             PETSC_ERR_ARG_SIZ,
             "deposit: %zu values for %zu spheres of %" PetscInt_FMT " components", values.size(),
             centres.size(), ncomp);
  DM dm;
  PetscScalar ****a;
  PetscCall(VecGetDM(local, &dm));
  PetscCall(DMDAVecGetArrayDOF(dm, local, &a));
  PetscCall(for_each_point(layout, centres, radii,
                           [&](std::size_t p, PetscInt i, PetscInt j, PetscInt k, PetscReal w) {
                             for (PetscInt c = 0; c < ncomp; ++c)
                               a[k][j][i][c] += w * values[p * ncomp + c];
                           }));
  PetscCall(DMDAVecRestoreArrayDOF(dm, local, &a));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode ParticleKernel::gather(const CellLayout &layout, std::span<const Vec3> centres,
                                      std::span<const PetscReal> radii, Vec local, PetscInt ncomp,
                                      std::span<PetscReal> out) const {
  PetscFunctionBeginUser;
  PetscCheck(out.size() == centres.size() * static_cast<std::size_t>(ncomp), PETSC_COMM_SELF,
             PETSC_ERR_ARG_SIZ,
             "gather: room for %zu values, %zu spheres of %" PetscInt_FMT " components", out.size(),
             centres.size(), ncomp);
  DM dm;
  PetscScalar ****a;
  PetscCall(VecGetDM(local, &dm));
  PetscCall(DMDAVecGetArrayDOFRead(dm, local, &a));
  std::fill(out.begin(), out.end(), 0.0);
  PetscCall(for_each_point(layout, centres, radii,
                           [&](std::size_t p, PetscInt i, PetscInt j, PetscInt k, PetscReal w) {
                             for (PetscInt c = 0; c < ncomp; ++c)
                               out[p * ncomp + c] += w * a[k][j][i][c];
                           }));
  PetscCall(DMDAVecRestoreArrayDOFRead(dm, local, &a));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode ParticleKernel::solid_fraction(const CellLayout &layout,
                                              std::span<const Vec3> centres,
                                              std::span<const PetscReal> radii, Vec work,
                                              Vec solid_fraction,
                                              std::span<const PetscReal> volume_share) const {
  PetscFunctionBeginUser;
  PetscCheck(volume_share.empty() || volume_share.size() == radii.size(), PETSC_COMM_SELF,
             PETSC_ERR_ARG_SIZ, "solid_fraction: %zu volume shares for %zu spheres",
             volume_share.size(), radii.size());
  static PetscLogEvent event = 0;
  if (!event) PetscCall(log::event("CplVoidFraction", &event));
  PetscCall(PetscLogEventBegin(event, 0, 0, 0, 0));
  std::vector<PetscReal> volume(radii.size());
  const PetscReal to_fraction = 4.0 / 3.0 * PETSC_PI / layout.cell_volume();
  for (std::size_t p = 0; p < radii.size(); ++p) {
    volume[p] = to_fraction * radii[p] * radii[p] * radii[p];
    if (!volume_share.empty()) volume[p] *= volume_share[p];
  }
  PetscCall(VecZeroEntries(work));
  PetscCall(deposit(layout, centres, radii, volume, 1, work));
  PetscCall(VecZeroEntries(solid_fraction));
  PetscCall(DMLocalToGlobal(layout.dm, work, ADD_VALUES, solid_fraction));
  PetscCall(PetscLogEventEnd(event, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace talus::coupling
