// Momentum exchange of the unresolved coupling: see include/talus/coupling/exchange.hpp.
#include "talus/coupling/exchange.hpp"

#include <algorithm>

#include "talus/core/log.hpp"
#include "talus/core/options.hpp"
#include "talus/coupling/regime.hpp"

namespace talus::coupling {

namespace {
static_assert(sizeof(Vec3) == 3 * sizeof(PetscReal), "Vec3 must be three packed reals");
std::span<PetscReal> flat(std::vector<Vec3> &v) { return {v.data()->data(), 3 * v.size()}; }
}  // namespace

PetscErrorCode single_sphere_view(dem::ParticleStore &store, SphereView *view) {
  PetscFunctionBeginUser;
  const PetscInt n = store.owned_bodies();
  PetscCheck(store.owned_spheres() == n, PETSC_COMM_SELF, PETSC_ERR_SUP,
             "The unresolved coupling takes single-sphere bodies; this rank has %" PetscInt_FMT
             " bodies made of %" PetscInt_FMT " spheres (clumps)",
             n, store.owned_spheres());
  auto &b = store.bodies();
  const auto &s = store.spheres();
  *view = SphereView{std::span<const Vec3>(s.position.data(), n),
                     std::span<const PetscReal>(s.radius.data(), n),
                     std::span<const PetscReal>(b.mass.data(), n),
                     std::span<const std::uint8_t>(b.flags.data(), n),
                     std::span<dem::FluidStepMotion>(b.fluid_motion.data(), n)};
  PetscFunctionReturn(PETSC_SUCCESS);
}

MomentumExchange::~MomentumExchange() { (void)destroy(); }

PetscErrorCode MomentumExchange::destroy() {
  PetscFunctionBeginUser;
  PetscCall(VecDestroy(&eps_local_));
  PetscCall(VecDestroy(&scalar_local_));
  PetscCall(VecDestroy(&vector_local_));
  PetscCall(VecDestroy(&gradient_));
  PetscCall(VecDestroy(&gradient_local_));
  PetscCall(VecDestroy(&reaction_local_));
  PetscCall(DMDestroy(&vector_dm_));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode MomentumExchange::set_from_options(MPI_Comm comm) {
  PetscFunctionBeginUser;
  PetscCall(drag::create_drag_law_from_options(comm, &drag_, &drag_name_));
  PetscCall(read_drag_integration(comm, &integration_));
  PetscCall(forces_.set_from_options(comm));
  PetscCall(kernel_.set_from_options(comm));
  PetscCall(smoother_.set_from_options(comm));
  std::string name, displacement, fluid_drag;
  PetscOptionsBegin(comm, "", "Fluid fields at the particles", "");
  PetscCall(opt::choice(PetscOptionsObject, "-coupling_interpolation",
                        "How fluid velocity and pressure gradient are read at a particle",
                        interpolation_names(), "trilinear", &name));
  PetscCall(opt::choice(PetscOptionsObject, "-coupling_displacement",
                        "How a particle feels the liquid its own motion displaces: implicit "
                        "(stable) or explicit (the last fluid step's velocity and pressure; "
                        "unstable in beds denser than a solid fraction of about 0.4)",
                        {"implicit", "explicit"}, "implicit", &displacement));
  PetscCall(opt::choice(PetscOptionsObject, "-coupling_fluid_drag",
                        "How the fluid takes the drag: reaction (the particles' exact reaction, "
                        "smoothed, plus K (u^n - u^{n+1}) with K smoothed), reaction_local (the "
                        "same with K unsmoothed), reaction_iterated (the exact reaction smoothed "
                        "plus G [K (u^n - u^{n+1})], the fluid step retaken until converged) or "
                        "implicit (K (u_p - u^{n+1}) of unsmoothed kernel fields: no time-step lag)",
                        {"reaction", "implicit", "reaction_local", "reaction_iterated"}, "reaction",
                        &fluid_drag));
  PetscOptionsEnd();
  fluid_drag_ = fluid_drag == "implicit"            ? FluidDrag::implicit
                : fluid_drag == "reaction_local"    ? FluidDrag::reaction_local
                : fluid_drag == "reaction_iterated" ? FluidDrag::reaction_iterated
                                                    : FluidDrag::reaction;
  if (fluid_drag_ == FluidDrag::reaction_iterated) PetscCall(iterated_.set_from_options(comm));
  interpolation_ = name == "kernel" ? Interpolation::kernel : Interpolation::trilinear;
  implicit_displacement_ = displacement == "implicit";
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode MomentumExchange::setup(const CellLayout &layout) {
  PetscFunctionBeginUser;
  PetscCall(destroy());
  if (!drag_)
    PetscCall(drag::create_drag_law_from_options(PetscObjectComm((PetscObject)layout.dm), &drag_,
                                                 &drag_name_));
  layout_ = layout;
  PetscCall(DMDACreateCompatibleDMDA(layout.dm, 3, &vector_dm_));
  PetscCall(DMCreateLocalVector(layout.dm, &eps_local_));
  PetscCall(VecDuplicate(eps_local_, &scalar_local_));
  PetscCall(DMCreateLocalVector(vector_dm_, &vector_local_));
  PetscCall(DMCreateGlobalVector(vector_dm_, &gradient_));
  PetscCall(VecDuplicate(vector_local_, &gradient_local_));
  PetscCall(VecDuplicate(vector_local_, &reaction_local_));
  PetscCall(VecZeroEntries(reaction_local_));
  PetscCall(smoother_.setup(layout));
  if (fluid_drag_ == FluidDrag::reaction_iterated)
    PetscCall(iterated_.setup(layout, vector_dm_, smoother_));
  PetscCall(log::event("CplSample", &sample_event_));
  PetscCall(log::event("CplDrag", &kick_event_));
  PetscCall(log::event("CplExchange", &exchange_event_));
  PetscFunctionReturn(PETSC_SUCCESS);
}

void MomentumExchange::resize(std::size_t n) {
  for (auto *v : {&beta_, &eps_p_, &reynolds_, &diameter_, &rho_, &mu_, &m_eff_, &k_p_,
                  &c_drag_, &c_pressure_, &beta_eff_})
    v->resize(n);
  scratch_.resize(3 * n);
  for (auto *v : {&u_f_, &grad_p_, &f_pres_, &accel_, &drag_force_, &start_velocity_, &v_ref_,
                  &u_eff_})
    v->resize(n);
  if (impulse_.size() != n) impulse_.assign(n, Vec3::Zero());
}

Vec3 MomentumExchange::reference_velocity(const SphereView &spheres, std::size_t p,
                                          const Vec3 &sampled) const {
  if (spheres.motion.empty() || !implicit_displacement_) return sampled;
  const std::size_t b = spheres.body_of(p);
  const dem::FluidStepMotion &m = spheres.motion[b];
  if (m.mean_over <= 0) return sampled;  // new on the scene since the last fluid step
  if (spheres.body_position.empty()) return m.mean_velocity;  // a sphere at its body's centre
  // A clump's sphere: its mean velocity over the step, to first order in the step's rotation.
  return m.mean_velocity + m.mean_angular_velocity.cross(spheres.position[p] - spheres.body_position[b]);
}

PetscErrorCode MomentumExchange::update_fluid_fraction(const SphereView &spheres,
                                                       Vec fluid_fraction) {
  PetscFunctionBeginUser;
  PetscCall(kernel_.solid_fraction(layout_, spheres.position, spheres.radius, scalar_local_,
                                   fluid_fraction, spheres.volume_share));
  PetscCall(smoother_.smooth(fluid_fraction));
  PetscReal phi_max, d_max = 0.0;
  PetscCall(VecMax(fluid_fraction, nullptr, &phi_max));  // collective: the global maximum
  for (PetscReal r : spheres.radius) d_max = std::max(d_max, 2 * r);
  PetscCheck(phi_max < 1.0, PetscObjectComm((PetscObject)layout_.dm), PETSC_ERR_USER_INPUT,
             "The solid fraction of a cell reaches %g >= 1: the fluid fraction would vanish. The "
             "spheres are too large for the cells (%g m); use -coupling_void_fraction divided, a "
             "-coupling_smoothing_length of a few diameters, or coarser cells",
             (double)phi_max, (double)layout_.smallest_spacing());
  if (!warned_) {
    RegimeReport report;
    PetscCall(warn_if_out_of_range(PetscObjectComm((PetscObject)layout_.dm), drag_name_.c_str(),
                                   d_max, layout_.smallest_spacing(), phi_max, smoother_.length(),
                                   &report));
    warned_ = !report.in_range;
  }
  PetscCall(VecScale(fluid_fraction, -1.0));
  PetscCall(VecShift(fluid_fraction, 1.0));
  PetscCall(DMGlobalToLocal(layout_.dm, fluid_fraction, INSERT_VALUES, eps_local_));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode MomentumExchange::restore_fluid_fraction(Vec fluid_fraction) {
  PetscFunctionBeginUser;
  PetscCall(DMGlobalToLocal(layout_.dm, fluid_fraction, INSERT_VALUES, eps_local_));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode MomentumExchange::sample_fluid(const SphereView &spheres,
                                              std::span<const Vec3> velocities, Vec velocity_local,
                                              Vec pressure_local, PetscReal fluid_density,
                                              PetscReal fluid_viscosity, Vec source_local) {
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(sample_event_, 0, 0, 0, 0));
  const std::size_t n = spheres.size();
  resize(n);
  rho_f_ = fluid_density;
  const bool pressure_force = forces_.buoyancy == FluidForces::Buoyancy::pressure_gradient;
  PetscCall(kernel_.gather(layout_, spheres.position, spheres.radius, eps_local_, 1, eps_p_));
  PetscCall(cell_pressure_gradient(layout_, pressure_local, eps_local_, source_local, gradient_));
  PetscCall(DMGlobalToLocal(vector_dm_, gradient_, INSERT_VALUES, gradient_local_));
  if (interpolation_ == Interpolation::trilinear) {
    PetscCall(interpolate_trilinear(layout_, velocity_local, 3, spheres.position, flat(u_f_)));
    PetscCall(interpolate_trilinear(layout_, gradient_local_, 3, spheres.position, flat(grad_p_)));
  } else {
    PetscCall(
        kernel_.gather(layout_, spheres.position, spheres.radius, velocity_local, 3, flat(u_f_)));
    PetscCall(kernel_.gather(layout_, spheres.position, spheres.radius, gradient_local_, 3,
                             flat(grad_p_)));
  }
  for (std::size_t p = 0; p < n; ++p) {
    diameter_[p] = 2 * spheres.radius[p];
    rho_[p] = fluid_density;
    mu_[p] = fluid_viscosity;
    reynolds_[p] = drag::slip_reynolds(fluid_density, diameter_[p],
                                       (u_f_[p] - velocities[p]).norm(), fluid_viscosity);
    // Archimedes' force needs gravity: set in kick().
    f_pres_[p] = pressure_force
                     ? (spheres.share(p) * pressure_gradient_force(diameter_[p], grad_p_[p])).eval()
                     : Vec3::Zero();
    // The displaced liquid's response to a change of the particle's velocity (exchange.hpp).
    const PetscReal eps = eps_p_[p], phi = 1.0 - eps;
    // The last step's u_f and grad p answer the displacement of the spheres over that step,
    // i.e. their MEAN velocity over it, which d(eps)/dt and the drag source saw; linearising
    // about the velocity at the step's end instead leaves beta c (v_end - v_mean) of lagged
    // force, which flips sign from step to step and grows in a sheared bed (exchange.hpp).
    v_ref_[p] = reference_velocity(spheres, p, velocities[p]);
    c_drag_[p] = implicit_displacement_ ? phi / eps : 0.0;
    c_pressure_[p] = implicit_displacement_ && pressure_force ? phi / (eps * eps) : 0.0;
    m_eff_[p] = spheres.mass[p] + spheres.share(p) * added_mass(forces_.virtual_mass_coefficient,
                                                                 diameter_[p], fluid_density);
  }
  const drag::DragInput in{reynolds_, eps_p_, diameter_, rho_, mu_};
  PetscCall(drag_->particle_coefficients(in, beta_));
  PetscCall(PetscLogEventEnd(sample_event_, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode MomentumExchange::kick(const SphereView &spheres, PetscReal h, const Vec3 &gravity,
                                      std::span<const Vec3> other_force,
                                      std::span<Vec3> velocities) {
  PetscFunctionBeginUser;
  const std::size_t n = spheres.size();
  PetscCheck(beta_.size() == n, PETSC_COMM_SELF, PETSC_ERR_ORDER,
             "MomentumExchange::sample_fluid must come before kick (%zu spheres sampled, %zu "
             "given)",
             beta_.size(), n);
  PetscCall(PetscLogEventBegin(kick_event_, 0, 0, 0, 0));
  const bool archimedes = forces_.buoyancy == FluidForces::Buoyancy::archimedes;
  PetscReal tau_min = PETSC_MAX_REAL;
  for (std::size_t p = 0; p < n; ++p) {
    if (archimedes) f_pres_[p] = spheres.share(p) * buoyancy_force(diameter_[p], rho_f_, gravity);
    // Drag against the effective fluid velocity with the displacement response (exchange.hpp).
    const PetscReal c = c_drag_[p] + c_pressure_[p];
    beta_eff_[p] = beta_[p] * (1.0 + c);
    u_eff_[p] = (u_f_[p] + c * v_ref_[p]) / (1.0 + c);
    if (beta_eff_[p] > 0) tau_min = std::min(tau_min, m_eff_[p] / beta_eff_[p]);
    Vec3 f = f_pres_[p] + spheres.mass[p] * gravity;
    if (!other_force.empty()) f += other_force[p];
    accel_[p] = f / m_eff_[p];
  }
  PetscCall(check_drag_step(PetscObjectComm((PetscObject)layout_.dm), integration_, h, tau_min));
  std::copy(velocities.begin(), velocities.end(), start_velocity_.begin());
  PetscCheck(spheres.motion.empty() || (spheres.body.empty() && spheres.motion.size() == n),
             PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ,
             "MomentumExchange::kick takes single spheres (one motion record each, %zu for %zu "
             "spheres); bodies of several spheres go through kick_bodies",
             spheres.motion.size(), n);
  advance_under_drag(integration_, h, beta_eff_, m_eff_, u_eff_, accel_, velocities, drag_force_);
  for (std::size_t p = 0; p < n; ++p) {
    // drag_force_ is the whole fluid force but f_pres over the sub-step. What the fluid gets
    // back is its part beta (u_f - v) at the sub-step's mean velocity v_mean = u_eff -
    // drag_force / beta_eff: the displacement part beta c_d (v_ref - v) is the particle's share
    // of the fluid's own response to the step's motion, which the fluid produces itself
    // through continuity and its implicit K (u^n - u^{n+1}); returned as well it would count
    // twice and bend the pore pressure by K c_d (v_mean - v_ref) / eps.
    Vec3 drag = Vec3::Zero(), v_mean = 0.5 * (start_velocity_[p] + velocities[p]);
    if (spheres.frozen(p)) {
      v_mean = velocities[p] = start_velocity_[p];
      drag = drag_force_[p] = beta_[p] * (u_f_[p] - velocities[p]);
    } else if (beta_eff_[p] > 0) {
      v_mean = u_eff_[p] - drag_force_[p] / beta_eff_[p];
      drag = beta_[p] * (u_f_[p] - v_mean);
    }
    if (!spheres.motion.empty()) spheres.motion[p].add(h, v_mean, Vec3::Zero());
    impulse_[p] += h * drag;
    step_impulse_ += h * drag;
    step_fluid_impulse_ += h * (drag_force_[p] + f_pres_[p]);
  }
  PetscCall(PetscLogEventEnd(kick_event_, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode MomentumExchange::deposit_impulses(const SphereView &spheres) {
  PetscFunctionBeginUser;
  const std::size_t n = spheres.size();
  PetscCheck(impulse_.size() == n, PETSC_COMM_SELF, PETSC_ERR_ORDER,
             "MomentumExchange: %zu spheres given for %zu accumulated impulses", n,
             impulse_.size());
  const PetscReal per_volume = 1.0 / layout_.cell_volume();
  scratch_.resize(3 * n);
  for (std::size_t p = 0; p < n; ++p)
    for (int c = 0; c < 3; ++c) scratch_[3 * p + c] = -impulse_[p][c] * per_volume;
  PetscCall(kernel_.deposit(layout_, spheres.position, spheres.radius, scratch_, 3, reaction_local_));
  std::fill(impulse_.begin(), impulse_.end(), Vec3::Zero());
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode MomentumExchange::exchange_fields(const SphereView &spheres, PetscReal dt_fluid,
                                                 Vec source, Vec coefficient,
                                                 Vec velocity_local) {
  PetscFunctionBeginUser;
  const bool implicit = fluid_drag_ == FluidDrag::implicit;
  PetscCheck(!implicit || velocity_local, PETSC_COMM_SELF, PETSC_ERR_ARG_NULL,
             "MomentumExchange::exchange_fields: -coupling_fluid_drag implicit needs the fluid's "
             "cell velocity u^n (ghosted local vector of vector_dm())");
  PetscCall(PetscLogEventBegin(exchange_event_, 0, 0, 0, 0));
  PetscCall(deposit_impulses(spheres));
  const std::size_t n = spheres.size();
  resize(n);
  const PetscReal per_volume = 1.0 / layout_.cell_volume();
  if (implicit) {
    // The lumping term, + sum_p w_pc beta_p (W u^n)_p / V (its cell sum is sum_c K_c u^n_c,
    // subtracted below): at the spheres' present places, the same as K's.
    PetscCall(kernel_.gather(layout_, spheres.position, spheres.radius, velocity_local, 3,
                             scratch_));
    for (std::size_t p = 0; p < n; ++p)
      for (int c = 0; c < 3; ++c) scratch_[3 * p + c] *= beta_[p] * per_volume * dt_fluid;
    PetscCall(kernel_.deposit(layout_, spheres.position, spheres.radius, scratch_, 3,
                              reaction_local_));
  }
  PetscCall(VecZeroEntries(source));
  PetscCall(DMLocalToGlobal(vector_dm_, reaction_local_, ADD_VALUES, source));
  PetscCall(VecZeroEntries(reaction_local_));
  PetscCall(VecScale(source, 1.0 / dt_fluid));
  if (!implicit) PetscCall(smoother_.smooth_components(source, 3));
  last_step_impulse_ = step_impulse_;
  last_step_fluid_impulse_ = step_fluid_impulse_;
  // The step's mean velocity of every body, for the next v_ref.
  for (dem::FluidStepMotion &m : spheres.motion) m.close_step();
  step_impulse_ = step_fluid_impulse_ = Vec3::Zero();

  for (std::size_t p = 0; p < n; ++p) k_p_[p] = beta_[p] * per_volume;
  PetscCall(VecZeroEntries(scalar_local_));
  PetscCall(kernel_.deposit(layout_, spheres.position, spheres.radius, k_p_, 1, scalar_local_));
  PetscCall(VecZeroEntries(coefficient));
  PetscCall(DMLocalToGlobal(layout_.dm, scalar_local_, ADD_VALUES, coefficient));
  if (implicit)
    PetscCall(subtract_lumped_drag(coefficient, velocity_local, source));
  else if (fluid_drag_ == FluidDrag::reaction)
    PetscCall(smoother_.smooth(coefficient));
  PetscCall(PetscLogEventEnd(exchange_event_, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode MomentumExchange::subtract_lumped_drag(Vec coefficient, Vec velocity_local,
                                                      Vec source) const {
  const PetscScalar ***k;
  const PetscScalar ****u;
  PetscScalar ****s;
  PetscFunctionBeginUser;
  // S_c -= K_c u^n_c: with the fluid's S + K (u^n - u^{n+1}) the drag becomes
  // sum_p w_pc beta_p (v_mean,p + (W u^n)_p - u_f,p) / V - K_c u^{n+1}_c (exchange.hpp).
  PetscCall(DMDAVecGetArrayRead(layout_.dm, coefficient, &k));
  PetscCall(DMDAVecGetArrayDOFRead(vector_dm_, velocity_local, &u));
  PetscCall(DMDAVecGetArrayDOF(vector_dm_, source, &s));
  PetscCall(layout_.for_each_owned([&](PetscInt i, PetscInt j, PetscInt kz) {
    for (int c = 0; c < 3; ++c)
      s[kz][j][i][c] -= PetscRealPart(k[kz][j][i]) * PetscRealPart(u[kz][j][i][c]);
  }));
  PetscCall(DMDAVecRestoreArrayDOF(vector_dm_, source, &s));
  PetscCall(DMDAVecRestoreArrayDOFRead(vector_dm_, velocity_local, &u));
  PetscCall(DMDAVecRestoreArrayRead(layout_.dm, coefficient, &k));
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace talus::coupling
