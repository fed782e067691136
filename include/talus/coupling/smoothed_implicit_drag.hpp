// The smoothed drag taken implicitly in the fluid: -coupling_fluid_drag reaction_iterated
// (include/talus/coupling/exchange.hpp). The fluid's momentum equation gets, per unit volume,
//
//     F = S + G [K (u^n - u^{n+1})],
//
// S the particles' exact reaction over the step, smoothed (S = G [-sum_p w_pc J_p / (V dt)]),
// K_c = sum_p w_pc beta_p / V the local drag coefficient, G = (I - l^2 Lap_h)^-1 the smoother
// (smoothing.hpp): backward Euler of the smoothed reaction G [K (v - u)] about the step's
// explicit one, the paper's smoothed model (../shared/papers/004, Sec. 3.1, l = 2 d_s) without
// the lag or the inertia of the other modes' K (u^n - u^{n+1}) (exchange.hpp). G K is dense,
// so the fluid step is taken again (flow::Fluid::keep_state / restore_state): each take is the
// reaction_local step, S + K (u^n - u^{n+1}) with K local and implicit, plus a lagged source
//     s = (G - I) K (u^n - u^{n+1}),
// whose fixed point is F above: r(s) = s - (G - I) K (u^n - U(s)) = 0, U the fluid's answer.
// The fluid step is affine in its source, so r is affine in s, J s = r(s) - r(0) is linear and
// one take gives one product with J. The plain iteration s_{k+1} = (G - I) K (u^n - U(s_k))
// contracts by (1 - g) K dt / (eps rho + K dt) per take for a pattern whose smoothing factor is
// g (its Fourier symbol 1 / (1 + l^2 k^2)): ~1 - eps rho / (K dt) in a dense bed (the Couette
// bed at 1.4e-2 s: K dt / rho ~ 1e2, g down to 1 / (1 + 12 l^2 / h^2) = 0.008), i.e. hundreds
// of takes. So the takes solve J delta = -r(s0) by a Krylov method (PETSc KSP, prefix
// coupling_iterated_) on a MATSHELL whose product is one take, J z = r(s0 + z) - r(s0),
// preconditioned (PCSHELL) by the fluid's response to a source modelled by its inertia,
// implicit viscosity and local drag,
//     R_m^-1 = E A + K,   A = rho / dt - theta mu Lap_h,   E = diag(eps)
// (the momentum equation per unit volume; theta mu = 1/2 mu with -flow_viscous implicit, 0
// with explicit viscosity; no pressure): J_m = I + (G - I) K R_m, applied as J_m^-1 x =
// R_m^-1 z with, multiplied through by G^-1 = I - l^2 Lap_h (sparse),
//     (G^-1 E A + K) z = G^-1 x,
// a sparse system per component (the product of two 7-point stencils; GMRES, KSP prefix
// coupling_iterated_model_). The default Krylov method is FGMRES with right preconditioning:
// right, so that the residual it minimises and tests is the true r, not a preconditioned one;
// flexible, because the preconditioner is itself an inner Krylov solve (not exactly the same
// linear operator at every application), and because FGMRES keeps the preconditioned
// directions, so the solution is built from them without another model solve. One take per
// Krylov iteration, plus the first take (r(0)) and the take of the solution.
// The model's viscosity matters: without it J_m is near-singular for the cell-scale patterns
// in the bed ((eps rho + g K dt) / (eps rho + K dt) ~ 0.01) and the takes diverged on the
// Couette bed at 1.4e-2 s, where the implicit viscous term is ~40 eps rho / dt at the cell
// scale. The model decides only how fast the takes converge, not what to: a step is done when
// a take has ||r|| <= rtol (||S|| + ||G K (u^n - U)||) (2-norms over cells and components).
// The Krylov solve stops when its residual is below half that (KSP atol = rtol/2 of the scale
// at its start, KSP rtol 0) or when it has used the takes left but one, the solution is taken,
// and the solve restarts from that take if it is not done; a step not done within
// -coupling_iterated_max_takes stops the run naming the options. The KSP's tolerances and
// iteration limit are thus set each step from these two options; its other options
// (-coupling_iterated_ksp_type, _monitor, _converged_reason, _gmres_restart, ...) are the
// user's.
// Momentum: S is the same exact reaction as in the other modes (tests/unit/
// coupling_balance_test.cpp, to round-off); s sums to zero over the cells (G conserves, to its
// CG tolerance), so what the fluid receives in total is reaction_local's.
//
// Options: -coupling_iterated_rtol (1e-4), -coupling_iterated_max_takes (30),
// -coupling_iterated_ksp_* / _pc_* (the takes' Krylov solve, default fgmres with the model as
// PCSHELL), -coupling_iterated_model_ksp_* / _pc_* (the model's solves, default gmres to 1e-8).
// Covered by tests/unit/coupling_iterated_drag_test.cpp (the fixed point with a model fluid)
// and tests/cases/segregation.cmake (segregation_iterated_step_*: the sheared bed at the large
// fluid step against the smoothed reaction at 8.75e-4 s).
#pragma once
#include <petscksp.h>

#include <array>
#include <functional>

#include "talus/coupling/cell_layout.hpp"
#include "talus/coupling/smoothing.hpp"

namespace talus::coupling {

class SmoothedImplicitDrag {
 public:
  // One take: the fluid step from the kept state with the exchange source `source` (S + s,
  // dof 3, global); writes the fluid's cell velocity U of that take into `velocity` (dof 3).
  using Take = std::function<PetscErrorCode(Vec source, Vec velocity)>;

  SmoothedImplicitDrag() = default;
  SmoothedImplicitDrag(const SmoothedImplicitDrag &) = delete;
  SmoothedImplicitDrag &operator=(const SmoothedImplicitDrag &) = delete;
  ~SmoothedImplicitDrag();

  PetscErrorCode set_from_options(MPI_Comm comm);
  // After smoother.setup(layout) with a length > 0 (a zero length is refused: G = I, use
  // reaction_local). `vector_dm`: dof-3 twin of layout.dm. Keeps the smoother.
  PetscErrorCode setup(const CellLayout &layout, DM vector_dm, Smoother &smoother);

  // Starts a fluid step: the step's K (cell DMDA), fluid fraction (cell DMDA), density, dt,
  // the implicit part of the fluid's viscosity (theta mu, Pa s; 0 when explicit), the fluid's
  // cell velocity u^n and the exchange source S (dof 3).
  PetscErrorCode begin_step(Vec coefficient, Vec fluid_fraction, PetscReal density, PetscReal dt,
                            PetscReal implicit_viscosity, Vec velocity, Vec source);
  // Takes the step: calls `take` until a take is converged; that last take is the step (its
  // source is take_source()). PETSC_ERR_NOT_CONVERGED past -coupling_iterated_max_takes.
  PetscErrorCode solve(const Take &take);
  Vec take_source() const { return take_source_; }  // S + s of the last take (dof 3, global)
  PetscInt takes() const { return takes_; }
  PetscReal residual() const { return residual_; }  // ||r|| / (||S|| + ||G K (u^n - U)||)

 private:
  PetscErrorCode destroy();
  // s = s0 + correction, one take with S + s, and r(s) into residual3_ (norm_, scale_).
  PetscErrorCode take_with(Vec correction);
  PetscErrorCode evaluate();                    // r(s) of the take's U into residual3_
  PetscErrorCode model_inverse(Vec x, Vec y);  // y = J_m^-1 x
  static PetscErrorCode apply_takes(Mat op, Vec z, Vec y);   // y = J z = r(s0 + z) - r(s0)
  static PetscErrorCode apply_model(PC model, Vec x, Vec y);  // y = J_m^-1 x

  Smoother *smoother_ = nullptr;
  const Take *take_ = nullptr;  // during solve
  PetscReal rtol_ = 1e-4;
  PetscInt max_takes_ = 30;
  Mat response_ = nullptr;  // R_m^-1 = E A + K
  // Per component: F_c, K F_c, R_m^-1 - K F_c, P_c, and P_c's solver.
  std::array<Mat, 3> average_{}, drag_average_{}, difference_{}, matrix_{};
  std::array<KSP, 3> ksp_{};
  Mat takes_operator_ = nullptr;  // J (MATSHELL, one take per product)
  KSP krylov_ = nullptr;          // J delta = -r(s0), preconditioned by J_m^-1 (PCSHELL)
  Vec k_ = nullptr;                                                    // cell DMDA
  Vec q_ = nullptr, smoothed_ = nullptr, r_ = nullptr, y_ = nullptr;  // cell DMDA, work
  Vec velocity_n_ = nullptr, source_ = nullptr, s_ = nullptr, take_source_ = nullptr;  // dof 3
  Vec velocity_ = nullptr;   // U of the last take (dof 3)
  Vec residual3_ = nullptr;  // r per component (dof 3)
  // The Krylov solve's start s0 and r(s0), its right-hand side -r(s0) and solution (dof 3).
  Vec base_s_ = nullptr, base_r_ = nullptr, rhs_ = nullptr, correction_ = nullptr;
  PetscReal source_norm_ = 0.0, norm_ = 0.0, scale_ = 0.0, residual_ = 0.0;
  PetscInt takes_ = 0;
  PetscLogEvent event_ = 0;
};

}  // namespace talus::coupling
