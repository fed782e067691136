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
// whose fixed point is F above. The plain iteration s_{k+1} = (G - I) K (u^n - U(s_k)), U the
// fluid's answer, contracts by (1 - g) K dt / (eps rho + K dt) per take for a pattern whose
// smoothing factor is g (its Fourier symbol 1 / (1 + l^2 k^2)): ~1 - eps rho / (K dt) in a
// dense bed (the Couette bed at 1.4e-2 s: K dt / rho ~ 1e2, g down to 1 / (1 + 12 l^2 / h^2)
// = 0.008), i.e. hundreds of takes. So each take is followed by a Newton step with the
// fluid's response to a source modelled by its inertia, implicit viscosity and local drag,
//     R_m^-1 = E A + K,   A = rho / dt - theta mu Lap_h,   E = diag(eps)
// (the momentum equation per unit volume; theta mu = 1/2 mu with -flow_viscous implicit, 0
// with explicit viscosity; no pressure): with r(s) = s - (G - I) K (u^n - U(s)),
//     J_m delta = -r,   J_m = I + (G - I) K R_m,
// multiplied through by G^-1 = I - l^2 Lap_h (sparse) and with z = R_m delta:
//     (G^-1 E A + K) z = -G^-1 r,   delta = (E A + K) z,
// a sparse system (the product of two 7-point stencils; GMRES, KSP prefix coupling_iterated_).
// The model's viscosity matters: without it J_m is near-singular for the cell-scale patterns
// in the bed ((eps rho + g K dt) / (eps rho + K dt) ~ 0.01) and the take diverged on the
// Couette bed at 1.4e-2 s, where the implicit viscous term is ~40 eps rho / dt at the cell
// scale. The model decides only how fast the takes converge, not what to: they stop when
// ||r|| <= rtol (||S|| + ||G K (u^n - U)||) (2-norms over cells and components), and a step
// that does not converge within the maximum number of takes stops the run naming the options.
// Momentum: S is the same exact reaction as in the other modes (tests/unit/
// coupling_balance_test.cpp, to round-off); s sums to zero over the cells (G conserves, to its
// CG tolerance), so what the fluid receives in total is reaction_local's.
//
// Options: -coupling_iterated_rtol (1e-4), -coupling_iterated_max_takes (30).
// Covered by tests/unit/coupling_iterated_drag_test.cpp (the fixed point with a model fluid)
// and tests/cases/segregation.cmake (segregation_iterated_step_*: the sheared bed at the large
// fluid step against the smoothed reaction at 8.75e-4 s).
#pragma once
#include <petscksp.h>

#include <array>
#include <vector>

#include "talus/coupling/cell_layout.hpp"
#include "talus/coupling/smoothing.hpp"

namespace talus::coupling {

class SmoothedImplicitDrag {
 public:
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
  // cell velocity u^n and the exchange source S (dof 3). Sets s = 0.
  PetscErrorCode begin_step(Vec coefficient, Vec fluid_fraction, PetscReal density, PetscReal dt,
                            PetscReal implicit_viscosity, Vec velocity, Vec source);
  // After a take with source S + s: `velocity` the fluid's cell velocity U of that take. Sets
  // *done when converged; otherwise updates s for the next take (an error past the maximum).
  PetscErrorCode correct(Vec velocity, bool *done);
  // S + s, the source of the next take (dof 3, global).
  Vec take_source() const { return take_source_; }
  PetscInt takes() const { return takes_; }
  PetscReal residual() const { return residual_; }  // ||r|| / (||S|| + ||G K (u^n - U)||)

 private:
  PetscErrorCode destroy();
  PetscErrorCode evaluate(Vec velocity, PetscReal *norm, PetscReal *scale);  // r into residual3_
  PetscErrorCode model_inverse(Vec x, Vec y);  // y = J_m^-1 x
  PetscErrorCode next_take(Vec direction);      // s = s0 + direction

  Smoother *smoother_ = nullptr;
  PetscReal rtol_ = 1e-4;
  PetscInt max_takes_ = 30;
  Mat response_ = nullptr;  // R_m^-1 = E A + K
  // Per component: F_c, K F_c, R_m^-1 - K F_c, P_c, and P_c's solver.
  std::array<Mat, 3> average_{}, drag_average_{}, difference_{}, matrix_{};
  std::array<KSP, 3> ksp_{};
  Vec k_ = nullptr;                                                    // cell DMDA
  Vec q_ = nullptr, smoothed_ = nullptr, r_ = nullptr, y_ = nullptr;  // cell DMDA, work
  Vec velocity_n_ = nullptr, source_ = nullptr, s_ = nullptr, take_source_ = nullptr;  // dof 3
  Vec residual3_ = nullptr;  // r per component (dof 3)
  // GMRES over the takes: the restart's s0 and r0, the Arnoldi basis v_i of J J_m^-1 and the
  // directions z_i = J_m^-1 v_i (dof 3), the rotated Hessenberg matrix, its Givens rotations
  // and right-hand side; krylov_ is the direction of the take under way (-1: none).
  Vec base_s_ = nullptr, base_r_ = nullptr;
  std::vector<Vec> basis_, directions_;
  std::vector<PetscReal> hessenberg_, cosine_, sine_, rotated_;
  PetscReal base_scale_ = 0.0;
  PetscInt krylov_ = -1;
  PetscReal source_norm_ = 0.0, residual_ = 0.0;
  PetscInt takes_ = 0;
  PetscLogEvent event_ = 0;
};

}  // namespace talus::coupling
