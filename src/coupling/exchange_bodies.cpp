// The DEM sub-step kick of rigid bodies that may be clumps: each sphere's fluid forces summed to
// its body as force and torque (include/talus/coupling/exchange.hpp, kick_bodies; the rotation's
// integration in include/talus/coupling/drag_integration.hpp). Per sphere i of body b, offset
// r_i = x_i - x_b, with the drag beta_i (1 + c_i) toward u_eff,i of the displacement response:
//   force   F_b = sum_i [beta_eff,i (u_eff,i - v - omega x r_i) + F_pres,i] + F_contact + m g,
//   torque  T_b = sum_i r_i x [beta_eff,i (u_eff,i - v - omega x r_i) + F_pres,i]  (+ contact
//           torque, kicked by the DEM),
//   mass    m_eff = m + sum_i share_i C_vm rho_f V_i (virtual mass on the translation; the added
//           rotational inertia of the spheres about the centre is left out).
// Order within a kick: the rotation with v at its start value, then the translation with the
// rotation's mean omega, so that the translational drag the body receives is exactly the sum of
// the per-sphere drags beta_i (u_f,i - v_mean - omega_mean x r_i) returned to the fluid at the
// spheres' places: the momentum exchange balances to round-off with clumps as with spheres.
// Covered by tests/unit/coupling_clump_test.cpp (terminal velocity against the sum of the
// spheres' drag, torque-free symmetric clump, torque in a shear flow, momentum balance, a stiff
// clump stable at h = 100 tau) and tests/mpi/coupling_rank_test.cpp (1, 2, 4 ranks).
#include "talus/coupling/exchange.hpp"

#include <algorithm>

#include "talus/core/log.hpp"

namespace talus::coupling {

PetscErrorCode MomentumExchange::kick_bodies(const SphereView &spheres, dem::Bodies &b,
                                             PetscInt owned, PetscReal h, const Vec3 &gravity) {
  PetscFunctionBeginUser;
  const std::size_t n = spheres.size();
  PetscCheck(beta_.size() == n, PETSC_COMM_SELF, PETSC_ERR_ORDER,
             "MomentumExchange::sample_fluid must come before kick_bodies (%zu spheres sampled, "
             "%zu given)",
             beta_.size(), n);
  PetscCheck(owned == 0 || static_cast<std::size_t>(b.first_sphere[owned - 1] +
                                                    b.sphere_count[owned - 1]) == n,
             PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ,
             "kick_bodies: %zu spheres given for %" PetscInt_FMT " bodies", n, owned);
  PetscCall(PetscLogEventBegin(kick_event_, 0, 0, 0, 0));
  const bool archimedes = forces_.buoyancy == FluidForces::Buoyancy::archimedes;
  for (auto *v : {&body_beta_, &body_m_eff_}) v->resize(owned);
  for (auto *v : {&body_u_, &body_accel_, &body_drag_, &body_omega_mean_}) v->resize(owned);
  for (std::size_t p = 0; p < n; ++p) {
    if (archimedes) f_pres_[p] = spheres.share(p) * buoyancy_force(diameter_[p], rho_f_, gravity);
    const PetscReal c = c_drag_[p] + c_pressure_[p];
    beta_eff_[p] = beta_[p] * (1.0 + c);
    u_eff_[p] = (u_f_[p] + c * v_ref_[p]) / (1.0 + c);
  }
  // Response times for the explicit scheme's check: translation and fastest rotational mode.
  PetscReal tau_min = PETSC_MAX_REAL;
  std::vector<RotationalModes> &modes = body_modes_;
  modes.resize(owned);
  for (PetscInt i = 0; i < owned; ++i) {
    const PetscInt first = b.first_sphere[i], last = first + b.sphere_count[i];
    // A frozen body: no drag, no acceleration, so advance_under_drag leaves it exactly still.
    body_beta_[i] = 0.0, body_m_eff_[i] = b.mass[i];
    body_u_[i] = body_accel_[i] = Vec3::Zero();
    modes[i] = RotationalModes{};
    if (b.flags[i] & dem::kFrozen) continue;
    const Eigen::Matrix3d R = b.orientation[i].toRotationMatrix();
    PetscReal beta = 0.0, m_eff = b.mass[i];
    Eigen::Matrix3d drag = Eigen::Matrix3d::Zero();
    for (PetscInt p = first; p < last; ++p) {
      beta += beta_eff_[p];
      m_eff += spheres.share(p) * added_mass(forces_.virtual_mass_coefficient, diameter_[p], rho_f_);
      const Vec3 r = R.transpose() * (spheres.position[p] - b.position[i]);
      drag += beta_eff_[p] * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
    }
    body_beta_[i] = beta;
    body_m_eff_[i] = m_eff;
    modes[i] = rotational_modes(b.principal_moments[i], drag);
    if (beta > 0) tau_min = std::min(tau_min, m_eff / beta);
    if (modes[i].fastest() > 0) tau_min = std::min(tau_min, 1.0 / modes[i].fastest());
  }
  PetscCall(check_drag_step(PetscObjectComm((PetscObject)layout_.dm), integration_, h, tau_min));

  for (PetscInt i = 0; i < owned; ++i) {
    const PetscInt first = b.first_sphere[i], last = first + b.sphere_count[i];
    body_omega_mean_[i] = b.angular_velocity[i];
    if (b.flags[i] & dem::kFrozen) continue;
    // Rotation, body frame, v held.
    const Eigen::Matrix3d R = b.orientation[i].toRotationMatrix();
    if (b.sphere_count[i] > 1) {
      Vec3 torque = Vec3::Zero();
      for (PetscInt p = first; p < last; ++p)
        torque += (spheres.position[p] - b.position[i])
                      .cross(beta_eff_[p] * (u_eff_[p] - b.velocity[i]) + f_pres_[p]);
      Vec3 omega = R.transpose() * b.angular_velocity[i];
      const Vec3 mean =
          advance_rotation_under_drag(integration_, h, modes[i], R.transpose() * torque, &omega);
      b.angular_velocity[i] = R * omega;
      b.angular_momentum[i] = R * omega.cwiseProduct(b.principal_moments[i]);
      body_omega_mean_[i] = R * mean;
    }
    // Translation toward the beta-weighted fluid velocity seen by the spheres moving with the
    // rotation's mean omega.
    Vec3 f = b.mass[i] * gravity + b.force[i], u = Vec3::Zero();
    for (PetscInt p = first; p < last; ++p) {
      f += f_pres_[p];
      u += beta_eff_[p] *
           (u_eff_[p] - body_omega_mean_[i].cross(spheres.position[p] - b.position[i]));
    }
    body_u_[i] = body_beta_[i] > 0 ? (u / body_beta_[i]).eval() : Vec3::Zero();
    body_accel_[i] = f / body_m_eff_[i];
  }
  PetscCheck(spheres.motion.empty() || spheres.motion.size() == static_cast<std::size_t>(owned),
             PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ,
             "kick_bodies: %zu motion records for %" PetscInt_FMT " bodies", spheres.motion.size(),
             owned);
  advance_under_drag(integration_, h, body_beta_, body_m_eff_, body_u_, body_accel_,
                     std::span<Vec3>(b.velocity.data(), owned), body_drag_);
  for (PetscInt i = 0; i < owned; ++i) {
    const PetscInt first = b.first_sphere[i], last = first + b.sphere_count[i];
    const bool frozen = b.flags[i] & dem::kFrozen;
    Vec3 v_mean = b.velocity[i];
    if (!frozen && body_beta_[i] > 0) {
      v_mean = body_u_[i] - body_drag_[i] / body_beta_[i];
    }
    if (!spheres.motion.empty()) spheres.motion[i].add(h, v_mean, body_omega_mean_[i]);
    Vec3 fluid_force = frozen ? Vec3::Zero() : body_drag_[i];
    for (PetscInt p = first; p < last; ++p) {
      const Vec3 r = spheres.position[p] - b.position[i];
      const Vec3 v_sphere = v_mean + body_omega_mean_[i].cross(r);
      const Vec3 drag = beta_[p] * (u_f_[p] - v_sphere);
      drag_force_[p] = frozen ? drag : Vec3(beta_eff_[p] * (u_eff_[p] - v_sphere));
      if (frozen) fluid_force += drag;
      fluid_force += f_pres_[p];
      impulse_[p] += h * drag;
      step_impulse_ += h * drag;
    }
    step_fluid_impulse_ += h * fluid_force;
  }
  PetscCall(PetscLogEventEnd(kick_event_, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace talus::coupling
