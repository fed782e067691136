// Smoothing of the exchange fields (solid fraction, momentum source, implicit drag coefficient)
// by implicit diffusion, as Pirker, Kahrmanovic & Goniva (2011, Appl. Math. Model. 35, 2479)
// propose and the Couette paper (../shared/papers/004, Sec. 3.1) uses with length 2 d_s:
//
//     (I - l^2 Lap_h) q_smooth = q,
//
// one backward-Euler step of dq/dt = D Lap q with D t = l^2, l the smoothing length. Lap_h is
// the 7-point Laplacian of the cell grid with zero flux through non-periodic sides (walls) and
// wrap-around on periodic ones; flat axes (one cell) are left out. Why this form:
//  - conservative: the columns of I - l^2 Lap_h sum to one with zero-flux sides, so
//    sum_c q_smooth = sum_c q (to the solver tolerance): no solid volume or momentum is made or
//    lost;
//  - the smoothed field of a point source has second moment 2 l^2 along each axis (its Fourier
//    symbol is 1 / (1 + l^2 k^2 + O(k^4)) on the grid as in the continuum), the spread of a
//    diffusion over D t = l^2: the smoothing length is a diffusion length;
//  - it is a symmetric positive-definite solve (CG), well conditioned (kappa ~ 1 + 12 l^2 / h^2),
//    assembled once per grid.
//
// Options:
//   -coupling_smoothing_length l   (m, default 0 = no smoothing; >= 0)
//   KSP and PC under the prefix coupling_smoothing_ (defaults CG, Jacobi, rtol 1e-12).
// Covered by tests/unit/coupling_smoothing_test.cpp.
#pragma once
#include <petscksp.h>

#include "talus/coupling/cell_layout.hpp"

namespace talus::coupling {

class Smoother {
 public:
  Smoother() = default;
  Smoother(const Smoother &) = delete;
  Smoother &operator=(const Smoother &) = delete;
  ~Smoother();

  PetscErrorCode set_from_options(MPI_Comm comm);
  void set_length(PetscReal length) { length_ = length; }
  PetscReal length() const { return length_; }
  bool enabled() const { return length_ > 0; }

  // Assembles the operator on the layout's grid (call again after set_length).
  PetscErrorCode setup(const CellLayout &layout);
  // Smooths a global vector of layout.dm in place (nothing when the length is 0).
  PetscErrorCode smooth(Vec field);
  // Smooths each component of a global vector of a DMDA with the same layout and ncomp dof.
  PetscErrorCode smooth_components(Vec field, PetscInt ncomp);
  PetscInt iterations() const { return iterations_; }
  // The assembled I - l^2 Lap_h (G^-1, sparse; on a star-stencil twin of the cell DMDA with the
  // same ownership, so it multiplies the cell DMDA's global Vecs), after setup with l > 0.
  Mat inverse_operator() const { return matrix_; }
  // The same twin's [1/4, 1/2, 1/4] along `axis` (3/4 on the diagonal next to a wall): cell
  // values averaged to the faces normal to the axis and back, as the staggered fluid does with
  // what it is given per cell (smoothed_implicit_drag.hpp). Created; the caller destroys it.
  PetscErrorCode axis_average(const CellLayout &layout, int axis, Mat *filter) const;

 private:
  PetscErrorCode destroy();

  PetscReal length_ = 0.0;
  DM dm_ = nullptr;  // star-stencil twin of the cell DMDA (same ownership), for the matrix
  Mat matrix_ = nullptr;
  KSP ksp_ = nullptr;
  Vec rhs_ = nullptr, component_ = nullptr, scalar_ = nullptr;
  PetscInt iterations_ = 0;
  PetscLogEvent event_ = 0;
};

}  // namespace talus::coupling
