// The pressure Poisson equation of the variable-density, volume-averaged projection,
//   div( (eps_f / rho_eff) grad phi ) = [ div(eps u*) + (eps^{n+1} - eps^n) / dt ] / dt,
//   rho_eff = rho_f + dt D_f   (D_f = K / eps where eps and K are uniform; FaceCoefficients),
// discretised on the cell-centred grid with the usual 7-point MAC stencil. eps is the fluid
// volume fraction, K the implicit momentum-exchange (drag) coefficient (see fluid.hpp); with
// eps = 1 and K = 0 it is the plain variable-density equation div((1/rho) grad phi) = div(u*)/dt.
// Face values of rho and eps are means of the two cells beside the face, K enters per unit fluid
// volume (FaceCoefficients below, shared with
// the projection so that the two are exactly consistent): rho_f = (rho_L + rho_R) / 2 keeps a
// fluid at rest across a density jump exactly hydrostatic (tests/cases two_layer). Wall, slip
// and inflow sides are Neumann (u* already carries the boundary's normal velocity), outflow and
// open sides Dirichlet phi = 0 on the face. The matrix holds the negative operator, so it is
// symmetric positive (semi-)definite and CG applies; with no Dirichlet side the constant null
// space is attached and removed from the right-hand side.
//
// The KSP has options prefix `pressure_`: CG to a relative residual of 1e-9 (unpreconditioned
// norm). Its default preconditioner is chosen by -pressure_solver auto|boomeramg|mg (default
// auto): PETSc's geometric multigrid on the DMDA hierarchy (piecewise-constant interpolation,
// Galerkin coarse operators, Chebyshev/Jacobi smoothing, redundant LU on the coarsest of up to 4
// levels; options/solvers/pressure_mg.opts) when every rank's part of every axis halves at
// least twice leaving >= 2 cells, hypre BoomerAMG otherwise (a one-cell axis: 2D cases; odd
// cell counts). Why: in tests/benchmarks/poisson_benchmark.cpp (closed box, rtol 1e-9) PCMG
// needs more iterations (21 -> 27 from 32^3 to 128^3) than BoomerAMG (10 -> 15) but each is so
// much cheaper that a solve costs 3-8x less at 128^3, also across a 1000:1 density jump; and
// PCMG cannot coarsen a flat axis in PETSc 3.18. Any -pressure_pc_* option (for example the
// fragments options/solvers/pressure_boomeramg*.opts) overrides the default. The operator and preconditioner are rebuilt only when rho, eps or K changed
// (tracked through the PETSc object state of their Vecs) or, with K != 0, when dt changed.
#pragma once
#include <petscksp.h>

#include "talus/flow/stencil.hpp"
#include "talus/grid/grid.hpp"

namespace talus::flow {

// Face values of the projection's coefficients from ghosted cell arrays: the face p of
// component c lies between cells p - e_c and p. The face's control volume is half of each cell.
// rho and eps (the continuity flux eps_f u_f) take the mean of the two cells. The exchange
// enters the momentum equation the projection solves per unit FLUID volume (fluid.hpp),
//   rho du/dt = ... - grad p + F / eps,   F = S + K (u_c^n - u_c^{n+1}) per cell volume,
// whose integral along c over the face's control volume sums the two half cells: F / eps is
// averaged, not F and eps separately. In each half cell the interstitial velocity is the face's
// volume flux over that cell's fluid fraction, u_c = eps_f u_f / eps_c (continuity), so
//   source per fluid volume    s_f = (S_L / eps_L + S_R / eps_R) / 2,
//   drag per fluid volume      D_f = eps_f (K_L / eps_L^2 + K_R / eps_R^2) / 2   (times u_f).
// Where eps and K are uniform these are S / eps and K / eps, the plain means. At a step between
// a packed cell (eps_b, K_b) and clear liquid, the steady face drag D_f u_f = K_b U / (2 eps_b^2)
// is exactly that of the half cell of packing (Ergun's gradient over h / 2) for the superficial
// velocity U = eps_f u_f; the mean of K over the mean of eps gave (eps_b / eps_f)^2 ~ 0.3 of it
// (tests/mpi/flow_porous_test.cpp, PorousStep*).
struct FaceCoefficients {
  View rho, eps;
  View drag;             // K (kg m^-3 s^-1); drag.a == nullptr: no implicit exchange
  PetscReal dt = 0.0;    // the step K is implicit over
  PetscReal mean(const View &v, const Index &p, int c) const {
    return 0.5 * (v(p) + v(shifted(p, c, -1)));
  }
  // s_f: the face value of cell values a_L, a_R per cell volume, per unit fluid volume.
  PetscReal per_fluid_volume(PetscReal a_left, PetscReal a_right, const Index &p, int c) const {
    return 0.5 * (a_left / eps(shifted(p, c, -1)) + a_right / eps(p));
  }
  // D_f (kg m^-3 s^-1): the implicit drag per unit fluid volume on the face velocity.
  PetscReal drag_rate(const Index &p, int c) const {
    if (!drag.a) return 0.0;
    const Index m = shifted(p, c, -1);
    const PetscReal e_left = eps(m), e_right = eps(p);
    return mean(eps, p, c) * 0.5 *
           (drag(m) / (e_left * e_left) + drag(p) / (e_right * e_right));
  }
  // rho_eff = rho_f + dt D_f: the fluid mass per fluid volume plus the implicit drag.
  PetscReal effective_density(const Index &p, int c) const {
    return mean(rho, p, c) + dt * drag_rate(p, c);
  }
  // eps_f / rho_eff: the Poisson coefficient; dt times it is the projection's.
  PetscReal mobility(const Index &p, int c) const {
    return mean(eps, p, c) / effective_density(p, c);
  }
};

// The identity and state of a Vec (or of none), to notice that an operator's coefficient changed.
struct VecStamp {
  PetscObjectId id = 0;
  PetscObjectState state = -1;
  bool operator==(const VecStamp &) const = default;
  static PetscErrorCode of(Vec v, VecStamp *s);
};

// The cell fields the Poisson operator depends on (global Vecs on the cell DMDA).
struct PoissonCoefficients {
  Vec rho = nullptr, eps = nullptr;
  Vec drag = nullptr;  // nullptr: K = 0
  PetscReal dt = 0.0;
};

class PressureSolver {
 public:
  PressureSolver() = default;
  PressureSolver(const PressureSolver &) = delete;
  PressureSolver &operator=(const PressureSolver &) = delete;
  ~PressureSolver();

  // Creates the DMDA, matrix and KSP on the grid's layout; called again (the grid re-created
  // its DMDAs: Fluid::repartition), it first destroys those of the previous call.
  PetscErrorCode setup(const grid::Grid &grid);
  // Rebuilds the operator if one of the coefficients changed since the last call.
  PetscErrorCode update(const PoissonCoefficients &coefficients);
  // Solves A phi = b for the negative operator A (b = -rhs above), phi as initial guess.
  // A diverged solve is an error naming the step, the reason and the residual.
  PetscErrorCode solve(Vec b, Vec phi, PetscInt step);
  PetscInt iterations() const { return iterations_; }
  PetscInt rebuilds() const { return rebuilds_; }
  // The preconditioner type the KSP ended up with (after the -pressure_* options).
  PetscErrorCode preconditioner(PCType *type) const;

 private:
  PetscErrorCode assemble(const PoissonCoefficients &coefficients);
  PetscErrorCode destroy();

  const grid::Grid *grid_ = nullptr;
  DM dm_ = nullptr;  // star stencil, width 1, same layout as the cell DMDA
  Mat A_ = nullptr;
  KSP ksp_ = nullptr;
  MatNullSpace null_space_ = nullptr;
  VecStamp rho_stamp_{}, eps_stamp_{}, drag_stamp_{};
  PetscReal drag_dt_ = -1.0;
  PetscInt iterations_ = 0;
  PetscInt rebuilds_ = 0;
  PetscLogEvent setup_event_ = 0, solve_event_ = 0;
};

}  // namespace talus::flow
