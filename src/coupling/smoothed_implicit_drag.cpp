// The smoothed drag taken implicitly by retaking the fluid step: see
// include/talus/coupling/smoothed_implicit_drag.hpp.
#include "talus/coupling/smoothed_implicit_drag.hpp"

#include <cmath>

#include "talus/core/log.hpp"
#include "talus/core/options.hpp"

namespace talus::coupling {

SmoothedImplicitDrag::~SmoothedImplicitDrag() { (void)destroy(); }

PetscErrorCode SmoothedImplicitDrag::destroy() {
  PetscFunctionBeginUser;
  PetscCall(MatDestroy(&response_));
  for (int c = 0; c < 3; ++c) {
    PetscCall(KSPDestroy(&ksp_[c]));
    PetscCall(MatDestroy(&matrix_[c]));
    PetscCall(MatDestroy(&average_[c]));
    PetscCall(MatDestroy(&drag_average_[c]));
    PetscCall(MatDestroy(&difference_[c]));
  }
  for (Vec *v : {&k_, &q_, &smoothed_, &r_, &y_, &velocity_n_, &source_, &s_, &take_source_,
                 &residual3_, &base_s_, &base_r_})
    PetscCall(VecDestroy(v));
  for (auto *list : {&basis_, &directions_}) {
    for (Vec &v : *list) PetscCall(VecDestroy(&v));
    list->clear();
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SmoothedImplicitDrag::set_from_options(MPI_Comm comm) {
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, "", "Smoothed drag taken implicitly (-coupling_fluid_drag reaction_iterated)", "");
  PetscCall(opt::real(PetscOptionsObject, "-coupling_iterated_rtol",
                      "Fluid steps are retaken until ||s - (G - I) K (u^n - u^{n+1})|| <= rtol "
                      "(||S|| + ||G K (u^n - u^{n+1})||)",
                      1e-4, &rtol_, opt::Positive));
  PetscCall(opt::integer(PetscOptionsObject, "-coupling_iterated_max_takes",
                         "Most takes of one fluid step before the run stops", 30, &max_takes_, 1));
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
  for (Vec *v : {&velocity_n_, &source_, &s_, &take_source_, &residual3_, &base_s_, &base_r_})
    PetscCall(DMCreateGlobalVector(vector_dm, v));
  for (int c = 0; c < 3; ++c) {
    PetscCall(smoother.axis_average(layout, c, &average_[c]));
    PetscCall(KSPCreate(comm, &ksp_[c]));
    PetscCall(KSPSetOptionsPrefix(ksp_[c], "coupling_iterated_"));
    PetscCall(KSPSetType(ksp_[c], KSPGMRES));
    PetscCall(KSPSetTolerances(ksp_[c], 1e-8, 1e-50, PETSC_DEFAULT, PETSC_DEFAULT));
    PetscCall(KSPSetFromOptions(ksp_[c]));
  }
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
  PetscCall(VecZeroEntries(s_));
  PetscCall(VecCopy(source_, take_source_));
  takes_ = 0;
  krylov_ = -1;
  residual_ = 0.0;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SmoothedImplicitDrag::evaluate(Vec velocity, PetscReal *norm, PetscReal *scale) {
  PetscFunctionBeginUser;
  // r = s - (G - I) q,  q = K (u^n - U), per component, into residual3_.
  PetscReal r2 = 0.0, g2 = 0.0;
  for (PetscInt c = 0; c < 3; ++c) {
    PetscCall(VecStrideGather(velocity, c, q_, INSERT_VALUES));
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
  *norm = std::sqrt(r2);
  *scale = source_norm_ + std::sqrt(g2);
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SmoothedImplicitDrag::model_inverse(Vec x, Vec y) {
  PetscFunctionBeginUser;
  // J_m^-1 x = R_m^-1 P_c^-1 G^-1 x per component.
  for (PetscInt c = 0; c < 3; ++c) {
    PetscCall(VecStrideGather(x, c, r_, INSERT_VALUES));
    PetscCall(MatMult(smoother_->inverse_operator(), r_, q_));
    PetscCall(KSPSolve(ksp_[c], q_, y_));
    KSPConvergedReason reason;
    PetscCall(KSPGetConvergedReason(ksp_[c], &reason));
    PetscCheck(reason > 0, PetscObjectComm((PetscObject)ksp_[c]), PETSC_ERR_NOT_CONVERGED,
               "The model solve of -coupling_fluid_drag reaction_iterated did not converge "
               "(reason %d); check -coupling_iterated_ksp_*",
               (int)reason);
    PetscCall(MatMult(response_, y_, smoothed_));
    PetscCall(VecStrideScatter(smoothed_, c, y, INSERT_VALUES));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SmoothedImplicitDrag::next_take(Vec direction) {
  PetscFunctionBeginUser;
  PetscCall(VecWAXPY(s_, 1.0, base_s_, direction));
  PetscCall(VecWAXPY(take_source_, 1.0, source_, s_));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SmoothedImplicitDrag::correct(Vec velocity, bool *done) {
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(event_, 0, 0, 0, 0));
  ++takes_;
  PetscReal norm, scale;
  PetscCall(evaluate(velocity, &norm, &scale));
  residual_ = scale > 0 ? norm / scale : 0.0;
  *done = false;
  const auto h = [this](PetscInt i, PetscInt j) -> PetscReal & { return hessenberg_[j * (max_takes_ + 1) + i]; };
  if (krylov_ >= 0) {
    // GMRES on J (J_m^-1): this take was s0 + z_k, so J z_k = r - r0.
    const PetscInt k = krylov_;
    Vec w = basis_[k + 1];
    PetscCall(VecWAXPY(w, -1.0, base_r_, residual3_));
    for (PetscInt i = 0; i <= k; ++i) {  // modified Gram-Schmidt
      PetscScalar dot;
      PetscCall(VecDot(w, basis_[i], &dot));
      h(i, k) = PetscRealPart(dot);
      PetscCall(VecAXPY(w, -h(i, k), basis_[i]));
    }
    PetscReal next;
    PetscCall(VecNorm(w, NORM_2, &next));
    h(k + 1, k) = next;
    for (PetscInt i = 0; i < k; ++i) {  // the earlier rotations
      const PetscReal a = h(i, k), b = h(i + 1, k);
      h(i, k) = cosine_[i] * a + sine_[i] * b;
      h(i + 1, k) = -sine_[i] * a + cosine_[i] * b;
    }
    const PetscReal radius = std::hypot(h(k, k), h(k + 1, k));
    cosine_[k] = h(k, k) / radius;
    sine_[k] = h(k + 1, k) / radius;
    h(k, k) = radius;
    h(k + 1, k) = 0.0;
    rotated_[k + 1] = -sine_[k] * rotated_[k];
    rotated_[k] *= cosine_[k];
    const bool last = takes_ + 1 >= max_takes_ || next <= 0;
    if (std::abs(rotated_[k + 1]) > 0.5 * rtol_ * base_scale_ && !last) {
      PetscCall(VecScale(w, 1.0 / next));
      PetscCall(model_inverse(w, directions_[k + 1]));
      krylov_ = k + 1;
      PetscCall(next_take(directions_[k + 1]));
    } else {  // the least-squares step, and a take with it
      std::vector<PetscReal> y(rotated_.begin(), rotated_.begin() + k + 1);
      for (PetscInt i = k; i >= 0; --i) {
        for (PetscInt j = i + 1; j <= k; ++j) y[i] -= h(i, j) * y[j];
        y[i] /= h(i, i);
      }
      PetscCall(VecZeroEntries(residual3_));
      for (PetscInt i = 0; i <= k; ++i) PetscCall(VecAXPY(residual3_, y[i], directions_[i]));
      krylov_ = -1;
      PetscCall(next_take(residual3_));
    }
    PetscCall(PetscLogEventEnd(event_, 0, 0, 0, 0));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  *done = residual_ <= rtol_;
  if (!*done) {
    PetscCheck(takes_ < max_takes_, PetscObjectComm((PetscObject)ksp_[0]), PETSC_ERR_NOT_CONVERGED,
               "-coupling_fluid_drag reaction_iterated: the fluid step did not converge in "
               "-coupling_iterated_max_takes %" PetscInt_FMT " takes (relative residual %g "
               "against -coupling_iterated_rtol %g); raise either, or take a smaller step "
               "(-dt_max)",
               max_takes_, (double)residual_, (double)rtol_);
    // (Re)start GMRES from this take: s0, r0, v_0 = -r0 / |r0|, z_0 = J_m^-1 v_0.
    if (basis_.empty()) {
      basis_.assign(max_takes_ + 1, nullptr);
      directions_.assign(max_takes_ + 1, nullptr);
      for (auto *list : {&basis_, &directions_})
        for (Vec &x : *list) PetscCall(VecDuplicate(s_, &x));
      hessenberg_.assign((max_takes_ + 1) * (max_takes_ + 1), 0.0);
      cosine_.assign(max_takes_ + 1, 0.0);
      sine_.assign(max_takes_ + 1, 0.0);
      rotated_.assign(max_takes_ + 2, 0.0);
    }
    PetscCall(VecCopy(s_, base_s_));
    PetscCall(VecCopy(residual3_, base_r_));
    base_scale_ = scale;
    PetscCall(VecAXPBY(basis_[0], -1.0 / norm, 0.0, residual3_));
    std::fill(rotated_.begin(), rotated_.end(), 0.0);
    rotated_[0] = norm;
    PetscCall(model_inverse(basis_[0], directions_[0]));
    krylov_ = 0;
    PetscCall(next_take(directions_[0]));
  }
  PetscCall(PetscLogEventEnd(event_, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace talus::coupling
