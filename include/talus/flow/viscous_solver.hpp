// The implicit viscous step (-flow_viscous implicit): Crank-Nicolson for the part
// L u_c = div(mu_eff grad u_c) of the stress divergence, one linear system per velocity
// component, with the implicit momentum-exchange coefficient K in the same operator. On the
// predictor faces of component c, with theta = 1/2 and rho_eff = rho_f + dt D_f (s_f, D_f the
// exchange's source and coefficient per unit fluid volume at the face, pressure.hpp):
//   rho_eff u* - dt theta L u* = rho_f [u^n + dt (AB2 of A + V_T, + g)] + dt (s_f + D_f u^n)
//                               + dt (1 - theta) L u^n,
// A the advection, V_T the explicit transpose part (viscous.hpp), so that the Crank-Nicolson
// half keeps the second order of the Adams-Bashforth terms (Taylor-Green order test) and a step
// far above the explicit viscous limit 3 / (16 nu sum 1/h^2) stays stable (CN is A-stable).
// L is the explicit operator's gradient part exactly: the same face and edge viscosities
// (edge_viscosity) and the same boundary ghosts as talus::grid::Grid::velocity_to_local (the
// quadratic one through a wall or inflow value, zero gradient at slip, outflow and open sides;
// boundary faces along c are known values), so steady Poiseuille and Couette flow are exact to
// the solver tolerance in both modes. The quadratic ghost makes the rows next to a wall
// non-symmetric: GMRES.
//
// KSPs: options prefix `viscous_` (all three components), defaults GMRES + block Jacobi/ILU(0),
// relative tolerance 1e-10 (options/solvers/viscous.opts states them). The operators are rebuilt
// when mu, nu_t, rho, eps, K or dt changed (PETSc object states).
// Covered by tests/cases/flow.cmake (poiseuille_implicit, couette_implicit,
// taylor_green_implicit_*, flow_implicit_dt_10x_viscous_limit) and tests/mpi/flow_porous_test.cpp.
#pragma once
#include <petscksp.h>

#include <array>

#include "talus/flow/pressure.hpp"
#include "talus/grid/grid.hpp"

namespace talus::flow {

// The fields the operator depends on, for change detection.
struct ViscousCoefficients {
  Vec mu = nullptr, nu_t = nullptr, rho = nullptr, eps = nullptr, drag = nullptr;
  PetscReal dt = 0.0;
};

class ViscousSolver {
 public:
  static constexpr PetscReal theta = 0.5;  // Crank-Nicolson

  ViscousSolver() = default;
  ViscousSolver(const ViscousSolver &) = delete;
  ViscousSolver &operator=(const ViscousSolver &) = delete;
  ~ViscousSolver();

  // `faces`: the predictor faces of each component (empty for an inactive one). Called again
  // (the grid re-created its DMDAs: Fluid::repartition), it first destroys the previous call's.
  PetscErrorCode setup(const grid::Grid &grid, const std::array<Box, 3> &faces);
  // Adds dt [(1 - theta) L u^n + theta (the known boundary part of L)] to rhs on the faces of
  // component c; u and mu are ghosted (velocity_to_local, zero-gradient mu_eff).
  void add_explicit_part(int c, const View &u, const View &mu, PetscReal dt,
                         const View &rhs) const;
  // Rebuilds the operators if a coefficient changed; mu ghosted mu_eff, face as in the projection.
  PetscErrorCode update(const ViscousCoefficients &k, const View &mu, const FaceCoefficients &face);
  // Solves component c for u (global face Vec, also the initial guess); rhs as above, and equal
  // to u on the faces that are not predicted. A diverged solve is an error naming the step.
  PetscErrorCode solve(int c, Vec rhs, Vec u, PetscInt step);
  PetscInt iterations() const { return iterations_; }  // summed over the last three solves

 private:
  template <class Entry, class Face, class Wall>
  void visit_row(int c, const Index &p, const View &mu, Entry entry, Face face, Wall wall) const;
  PetscErrorCode assemble(int c, const View &mu, const FaceCoefficients &face);
  PetscErrorCode destroy();

  const grid::Grid *grid_ = nullptr;
  std::array<Box, 3> faces_{};
  std::array<DM, 3> dm_{};  // star stencil, width 1, the layout of grid.face_dm(c)
  std::array<Mat, 3> A_{};
  std::array<KSP, 3> ksp_{};
  std::array<VecStamp, 5> stamps_{};
  PetscReal dt_ = -1.0;
  PetscInt iterations_ = 0;
  PetscLogEvent setup_event_ = 0, solve_event_ = 0;
};

}  // namespace talus::flow
