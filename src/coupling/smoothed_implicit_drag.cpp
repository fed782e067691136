// The smoothed drag taken implicitly by retaking the fluid step: see
// include/talus/coupling/smoothed_implicit_drag.hpp.
#include "talus/coupling/smoothed_implicit_drag.hpp"

#include <cmath>

#include "talus/core/log.hpp"
#include "talus/core/options.hpp"

namespace talus::coupling {

namespace {

// KSPConvergedDefault, and a stop at the iteration limit from inside the Krylov cycle: GMRES
// and FGMRES, stopped only by their own limit, compute the true residual once more, which here
// is a take (a wasted one: the solution is taken anyway).
PetscErrorCode converged_or_out_of_takes(KSP ksp, PetscInt n, PetscReal rnorm,
                                         KSPConvergedReason *reason, void *context) {
  PetscInt max_it;
  PetscFunctionBeginUser;
  PetscCall(KSPConvergedDefault(ksp, n, rnorm, reason, context));
  PetscCall(KSPGetTolerances(ksp, nullptr, nullptr, nullptr, &max_it));
  if (*reason == KSP_CONVERGED_ITERATING && n >= max_it) *reason = KSP_DIVERGED_ITS;
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace

SmoothedImplicitDrag::~SmoothedImplicitDrag() { (void)destroy(); }

PetscErrorCode SmoothedImplicitDrag::destroy() {
  PetscFunctionBeginUser;
  PetscCall(KSPDestroy(&krylov_));
  PetscCall(MatDestroy(&takes_operator_));
  PetscCall(MatDestroy(&response_));
  for (int c = 0; c < 3; ++c) {
    PetscCall(KSPDestroy(&ksp_[c]));
    PetscCall(MatDestroy(&matrix_[c]));
    PetscCall(MatDestroy(&average_[c]));
    PetscCall(MatDestroy(&drag_average_[c]));
    PetscCall(MatDestroy(&difference_[c]));
  }
  for (Vec *v : {&k_, &q_, &smoothed_, &r_, &y_, &velocity_n_, &source_, &s_, &take_source_,
                 &velocity_, &residual3_, &base_s_, &base_r_, &rhs_, &correction_})
    PetscCall(VecDestroy(v));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SmoothedImplicitDrag::set_from_options(MPI_Comm comm) {
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, "", "Smoothed drag taken implicitly (-coupling_fluid_drag reaction_iterated)", "");
  PetscCall(opt::real(PetscOptionsObject, "-coupling_iterated_rtol",
                      "Fluid steps are retaken until ||s - (G - I) K (u^n - u^{n+1})|| <= rtol "
                      "(||S|| + ||G K (u^n - u^{n+1})||); sets the KSP coupling_iterated_'s "
                      "tolerances",
                      1e-4, &rtol_, opt::Positive));
  PetscCall(opt::integer(PetscOptionsObject, "-coupling_iterated_max_takes",
                         "Most takes of one fluid step before the run stops (one per iteration "
                         "of the KSP coupling_iterated_, plus one per restart and the last)",
                         30, &max_takes_, 1));
  PetscOptionsEnd();
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SmoothedImplicitDrag::setup(const CellLayout &layout, DM vector_dm,
                                           Smoother &smoother) {
  PetscFunctionBeginUser;
  PetscCall(destroy());
  MPI_Comm comm = PetscObjectComm((PetscObject)layout.dm);
  PetscCheck(smoother.enabled() && smoother.inverse_operator(), comm, PETSC_ERR_USER_INPUT,
             "-coupling_fluid_drag reaction_iterated smooths the implicit drag, but "
             "-coupling_smoothing_length is 0 (no smoothing): use -coupling_fluid_drag "
             "reaction_local, which is then the same model, or set a smoothing length");
  smoother_ = &smoother;
  if (!event_) PetscCall(log::event("CplIterated", &event_));
  PetscCall(MatDuplicate(smoother.inverse_operator(), MAT_COPY_VALUES, &response_));
  for (Vec *v : {&k_, &q_, &smoothed_, &r_, &y_}) PetscCall(DMCreateGlobalVector(layout.dm, v));
  for (Vec *v : {&velocity_n_, &source_, &s_, &take_source_, &velocity_, &residual3_, &base_s_,
                 &base_r_, &rhs_, &correction_})
    PetscCall(DMCreateGlobalVector(vector_dm, v));
  for (int c = 0; c < 3; ++c) {
    PetscCall(smoother.axis_average(layout, c, &average_[c]));
    PetscCall(KSPCreate(comm, &ksp_[c]));
    PetscCall(KSPSetOptionsPrefix(ksp_[c], "coupling_iterated_model_"));
    PetscCall(KSPSetType(ksp_[c], KSPGMRES));
    PetscCall(KSPSetTolerances(ksp_[c], 1e-8, 1e-50, PETSC_DEFAULT, PETSC_DEFAULT));
    PetscCall(KSPSetFromOptions(ksp_[c]));
  }
  // J as a shell with the vectors' layout (block size 3: the model splits the components).
  PetscInt n, N;
  PetscCall(VecGetLocalSize(s_, &n));
  PetscCall(VecGetSize(s_, &N));
  PetscCall(MatCreate(comm, &takes_operator_));
  PetscCall(MatSetSizes(takes_operator_, n, n, N, N));
  PetscCall(MatSetBlockSize(takes_operator_, 3));
  PetscCall(MatSetType(takes_operator_, MATSHELL));
  PetscCall(MatShellSetContext(takes_operator_, this));
  PetscCall(MatShellSetOperation(takes_operator_, MATOP_MULT,
                                 reinterpret_cast<void (*)(void)>(apply_takes)));
  PetscCall(MatSetUp(takes_operator_));
  PetscCall(KSPCreate(comm, &krylov_));
  PetscCall(KSPSetOptionsPrefix(krylov_, "coupling_iterated_"));
  PetscCall(KSPSetType(krylov_, KSPFGMRES));
  PetscCall(KSPSetPCSide(krylov_, PC_RIGHT));
  PetscCall(KSPSetOperators(krylov_, takes_operator_, takes_operator_));
  PC model;
  PetscCall(KSPGetPC(krylov_, &model));
  PetscCall(PCSetType(model, PCSHELL));
  PetscCall(PCShellSetContext(model, this));
  PetscCall(PCShellSetApply(model, apply_model));
  PetscCall(PCShellSetName(model, "the fluid's response to a source: inertia, implicit "
                                  "viscosity and local drag (smoothed_implicit_drag.hpp)"));
  void *default_test;
  PetscCall(KSPConvergedDefaultCreate(&default_test));
  PetscCall(KSPSetConvergenceTest(krylov_, converged_or_out_of_takes, default_test,
                                  KSPConvergedDefaultDestroy));
  PetscCall(KSPSetFromOptions(krylov_));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SmoothedImplicitDrag::begin_step(Vec coefficient, Vec fluid_fraction,
                                                PetscReal density, PetscReal dt,
                                                PetscReal implicit_viscosity, Vec velocity,
                                                Vec source) {
  PetscFunctionBeginUser;
  PetscCheck(smoother_, PETSC_COMM_SELF, PETSC_ERR_ORDER,
             "SmoothedImplicitDrag::setup must come before begin_step");
  PetscCall(VecCopy(coefficient, k_));
  // R_m^-1 = E A + K = diag(eps) (rho / dt - theta mu Lap_h) + K, -Lap_h = (G^-1 - I) / l^2.
  Mat g_inverse = smoother_->inverse_operator();
  const PetscReal l2 = smoother_->length() * smoother_->length();
  PetscCall(MatCopy(g_inverse, response_, SAME_NONZERO_PATTERN));
  PetscCall(MatScale(response_, implicit_viscosity / l2));
  PetscCall(MatShift(response_, density / dt - implicit_viscosity / l2));
  PetscCall(MatDiagonalScale(response_, fluid_fraction, nullptr));
  PetscCall(MatDiagonalSet(response_, k_, ADD_VALUES));
  // Per component c, with T_c = K F_c: P_c = G^-1 (R_m^-1 - T_c) + T_c.
  const MatReuse reuse = matrix_[0] ? MAT_REUSE_MATRIX : MAT_INITIAL_MATRIX;
  for (int c = 0; c < 3; ++c) {
    if (reuse == MAT_INITIAL_MATRIX) {
      PetscCall(MatDuplicate(average_[c], MAT_COPY_VALUES, &drag_average_[c]));
      PetscCall(MatDuplicate(response_, MAT_COPY_VALUES, &difference_[c]));
    } else {
      PetscCall(MatCopy(average_[c], drag_average_[c], SAME_NONZERO_PATTERN));
      PetscCall(MatCopy(response_, difference_[c], SAME_NONZERO_PATTERN));
    }
    PetscCall(MatDiagonalScale(drag_average_[c], k_, nullptr));
    PetscCall(MatAXPY(difference_[c], -1.0, drag_average_[c], SUBSET_NONZERO_PATTERN));
    PetscCall(MatMatMult(g_inverse, difference_[c], reuse, PETSC_DEFAULT, &matrix_[c]));
    PetscCall(MatAXPY(matrix_[c], 1.0, drag_average_[c], SUBSET_NONZERO_PATTERN));
    PetscCall(KSPSetOperators(ksp_[c], matrix_[c], matrix_[c]));
  }
  PetscCall(VecCopy(velocity, velocity_n_));
  PetscCall(VecCopy(source, source_));
  PetscCall(VecNorm(source_, NORM_2, &source_norm_));
  takes_ = 0;
  residual_ = 0.0;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SmoothedImplicitDrag::evaluate() {
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(event_, 0, 0, 0, 0));
  // r = s - (G - I) q,  q = K (u^n - U), per component, into residual3_.
  PetscReal r2 = 0.0, g2 = 0.0;
  for (PetscInt c = 0; c < 3; ++c) {
    PetscCall(VecStrideGather(velocity_, c, q_, INSERT_VALUES));
    PetscCall(VecStrideGather(velocity_n_, c, r_, INSERT_VALUES));
    PetscCall(VecAYPX(q_, -1.0, r_));
    PetscCall(VecPointwiseMult(q_, q_, k_));
    PetscCall(VecCopy(q_, smoothed_));
    PetscCall(smoother_->smooth(smoothed_));
    PetscCall(VecStrideGather(s_, c, r_, INSERT_VALUES));
    PetscCall(VecAXPBYPCZ(r_, -1.0, 1.0, 1.0, smoothed_, q_));
    PetscCall(VecStrideScatter(r_, c, residual3_, INSERT_VALUES));
    PetscReal rn, gn;
    PetscCall(VecNorm(r_, NORM_2, &rn));
    PetscCall(VecNorm(smoothed_, NORM_2, &gn));
    r2 += rn * rn;
    g2 += gn * gn;
  }
  norm_ = std::sqrt(r2);
  scale_ = source_norm_ + std::sqrt(g2);
  PetscCall(PetscLogEventEnd(event_, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SmoothedImplicitDrag::take_with(Vec correction) {
  PetscFunctionBeginUser;
  PetscCall(VecWAXPY(s_, 1.0, base_s_, correction));
  PetscCall(VecWAXPY(take_source_, 1.0, source_, s_));
  PetscCall((*take_)(take_source_, velocity_));
  ++takes_;
  PetscCall(evaluate());
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SmoothedImplicitDrag::model_inverse(Vec x, Vec y) {
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(event_, 0, 0, 0, 0));
  // J_m^-1 x = R_m^-1 P_c^-1 G^-1 x per component.
  for (PetscInt c = 0; c < 3; ++c) {
    PetscCall(VecStrideGather(x, c, r_, INSERT_VALUES));
    PetscCall(MatMult(smoother_->inverse_operator(), r_, q_));
    PetscCall(KSPSolve(ksp_[c], q_, y_));
    KSPConvergedReason reason;
    PetscCall(KSPGetConvergedReason(ksp_[c], &reason));
    PetscCheck(reason > 0, PetscObjectComm((PetscObject)ksp_[c]), PETSC_ERR_NOT_CONVERGED,
               "The model solve of -coupling_fluid_drag reaction_iterated did not converge "
               "(reason %d); check -coupling_iterated_model_ksp_*",
               (int)reason);
    PetscCall(MatMult(response_, y_, smoothed_));
    PetscCall(VecStrideScatter(smoothed_, c, y, INSERT_VALUES));
  }
  PetscCall(PetscLogEventEnd(event_, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SmoothedImplicitDrag::apply_takes(Mat op, Vec z, Vec y) {
  SmoothedImplicitDrag *self;
  PetscFunctionBeginUser;
  PetscCall(MatShellGetContext(op, &self));
  PetscCall(self->take_with(z));
  PetscCall(VecWAXPY(y, -1.0, self->base_r_, self->residual3_));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SmoothedImplicitDrag::apply_model(PC model, Vec x, Vec y) {
  SmoothedImplicitDrag *self;
  PetscFunctionBeginUser;
  PetscCall(PCShellGetContext(model, &self));
  PetscCall(self->model_inverse(x, y));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SmoothedImplicitDrag::solve(const Take &take) {
  PetscFunctionBeginUser;
  PetscCheck(smoother_, PETSC_COMM_SELF, PETSC_ERR_ORDER,
             "SmoothedImplicitDrag::setup must come before solve");
  take_ = &take;
  PetscCall(VecZeroEntries(base_s_));
  PetscCall(VecZeroEntries(correction_));
  PetscCall(take_with(correction_));  // s = 0: the reaction_local step
  for (;;) {
    residual_ = scale_ > 0 ? norm_ / scale_ : 0.0;
    if (residual_ <= rtol_) break;
    // Needs one take per Krylov iteration and one for its solution.
    PetscCheck(takes_ + 2 <= max_takes_, PetscObjectComm((PetscObject)krylov_),
               PETSC_ERR_NOT_CONVERGED,
               "-coupling_fluid_drag reaction_iterated: the fluid step did not converge in "
               "-coupling_iterated_max_takes %" PetscInt_FMT " takes (relative residual %g "
               "against -coupling_iterated_rtol %g); raise either, or take a smaller step "
               "(-dt_max)",
               max_takes_, (double)residual_, (double)rtol_);
    // The Krylov solve from this take: J delta = -r(s0), s0 the take's s.
    PetscCall(VecCopy(s_, base_s_));
    PetscCall(VecCopy(residual3_, base_r_));
    PetscCall(VecAXPBY(rhs_, -1.0, 0.0, residual3_));
    PetscCall(KSPSetTolerances(krylov_, 0.0, 0.5 * rtol_ * scale_, PETSC_DEFAULT,
                               max_takes_ - takes_ - 1));
    PetscCall(KSPSolve(krylov_, rhs_, correction_));
    PetscCall(take_with(correction_));
  }
  take_ = nullptr;
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace talus::coupling
