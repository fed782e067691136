// From particles to cell fields and back: the solid (and so fluid) volume fraction of every
// fluid cell, and the kernel that also deposits the momentum source and gathers cell values at
// the particles, so both directions of the exchange use the same weights.
//
// Every sphere is represented by weighted points x_p + r_p o_j with weights w_j, sum_j w_j = 1:
//   centre   one point at the centre, w = 1: the whole sphere volume goes to the cell holding
//            its centre (CFDEM's "centre"; exact per cell when spheres do not straddle faces,
//            noisy when they do and cells are small);
//   divided  the sphere cut into equal-volume pieces, one point in each: S radial shells of
//            equal volume (radii r (k/S)^(1/3)), each cut into B polar bands of equal area
//            (equal steps in cos(theta), Archimedes' hat-box theorem) and 2B azimuthal sectors,
//            the point at the shell's volume-median radius and the middle of band and sector,
//            every other shell turned by half a sector; w = 1 / (2 S B^2). The volume spread
//            over the cells a sphere overlaps converges to the exact overlap as S, B grow
//            (the test measures the order), and sum over cells = sum of sphere volumes exactly.
// How a point is given to cells (-coupling_void_fraction_assignment):
//   cell     all of it to the cell holding it: phi_c = sum_p sum_j w_j V_p [x_pj in c] / V_cell;
//   linear   cloud-in-cell: shared between the 8 cell centres around it with trilinear weights
//            (clamped to the first/last centre within half a cell of a non-periodic side, so
//            nothing is lost at walls), phi_c = sum_p sum_j w_j V_p L_c(x_pj) / V_cell.
// Why linear exists: with `cell`, phi jumps by w_j V_p / V_cell whenever a point crosses a face,
// however little the sphere moved. VANS continuity turns the jump into a source
// (eps^{n+1} - eps^n) / dt, so a bed at rest jiggling by a micrometre makes pressure pulses that
// grow as 1/dt (700 grains at rest, 2.4 x 2.4 x 1.5 mm cells: fluid speeds of 0.2 m/s at
// dt = 3e-5 s; tests/cases/segregation.cmake, segregation_rest_*). With linear, phi is a
// continuous, piecewise-linear function of the positions and d(phi)/dt is bounded by the
// particles' speeds. Fluid fraction eps_c = 1 - phi_c (Couette paper ../shared/papers/004,
// eqs. 3-5: alpha_f).
//
// Parallel: each rank deposits its OWNED spheres into a ghosted local vector of the cell DMDA,
// then DMLocalToGlobal(ADD_VALUES) sums every ghost cell into its owner (periodic images
// included), so the field does not depend on the number of ranks (to the order of a sum).
//
// Options:
//   -coupling_void_fraction centre|divided   (default divided)
//   -coupling_void_fraction_shells S         (default 2, >= 1)
//   -coupling_void_fraction_bands B          (default 4, >= 1; 2 S B^2 points per sphere)
//   -coupling_void_fraction_assignment cell|linear   (default cell)
// Covered by tests/unit/coupling_void_fraction_test.cpp (exact totals and per-cell volumes,
// spherical-cap convergence) and tests/mpi/coupling_rank_test.cpp (1, 2, 3, 4 ranks).
#pragma once
#include <petscdmda.h>

#include <span>
#include <string>
#include <vector>

#include "talus/coupling/cell_layout.hpp"

namespace talus::coupling {

enum class VoidFractionMethod { centre, divided };
const std::vector<std::string> &void_fraction_method_names();  // in enum order
enum class PointAssignment { cell, linear };
const std::vector<std::string> &point_assignment_names();  // in enum order

class ParticleKernel {
 public:
  ParticleKernel() { configure(VoidFractionMethod::divided, 2, 4); }
  PetscErrorCode set_from_options(MPI_Comm comm);
  void configure(VoidFractionMethod method, PetscInt shells, PetscInt bands,
                 PointAssignment assignment = PointAssignment::cell);

  VoidFractionMethod method() const { return method_; }
  PointAssignment assignment() const { return assignment_; }
  std::size_t points_per_sphere() const { return offsets_.size(); }
  // Unit offsets o_j (|o_j| < 1) and the common weight.
  const std::vector<Vec3> &offsets() const { return offsets_; }
  PetscReal weight() const { return weight_; }

  // local[c'][c] += w_j L_c'(x_p + r_p o_j) values[p * ncomp + c] for every sphere p, point j
  // and cell c' the point is assigned to (L = 1 for its own cell with `cell`).
  // `local` is a ghosted local vector of a DMDA with the layout's cells and ncomp dof; the
  // caller zeroes it and sums it into the owners (DMLocalToGlobal ADD_VALUES).
  PetscErrorCode deposit(const CellLayout &layout, std::span<const Vec3> centres,
                         std::span<const PetscReal> radii, std::span<const PetscReal> values,
                         PetscInt ncomp, Vec local) const;
  // out[p * ncomp + c] = sum_j w_j sum_c' L_c'(x_pj) local[c'][c]: the transpose of deposit,
  // from a local vector whose ghosts are up to date.
  PetscErrorCode gather(const CellLayout &layout, std::span<const Vec3> centres,
                        std::span<const PetscReal> radii, Vec local, PetscInt ncomp,
                        std::span<PetscReal> out) const;

  // Solid volume fraction of every cell into `solid_fraction` (a global vector of layout.dm)
  // from this rank's owned spheres; `work` is a local vector of layout.dm. `volume_share`
  // (one factor per sphere, or empty: all 1) scales each sphere's volume: the spheres of a
  // clump overlap, and each gives its volume times V_body / sum_j V_j, so a clump puts its
  // own volume into the cells (exchange.hpp, SphereView::volume_share).
  PetscErrorCode solid_fraction(const CellLayout &layout, std::span<const Vec3> centres,
                                std::span<const PetscReal> radii, Vec work, Vec solid_fraction,
                                std::span<const PetscReal> volume_share = {}) const;

 private:
  template <class F>
  PetscErrorCode for_each_point(const CellLayout &layout, std::span<const Vec3> centres,
                                std::span<const PetscReal> radii, F &&f) const;

  VoidFractionMethod method_ = VoidFractionMethod::divided;
  PointAssignment assignment_ = PointAssignment::cell;
  PetscInt shells_ = 2, bands_ = 4;
  std::vector<Vec3> offsets_;
  PetscReal weight_ = 1.0;
};

}  // namespace talus::coupling
