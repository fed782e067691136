// The unresolved CFD-DEM momentum exchange of one fluid step (Couette paper
// ../shared/papers/004, eqs. 1, 4, 5; CFDEM's "model A"): what the particles feel from the
// fluid, how their drag is integrated over the DEM sub-steps, and what the fluid gets back.
//
// Per fluid step of length dt_f, for the owned spheres (of single-sphere bodies, or of clumps:
// then each sphere's forces are summed to its body, kick_bodies, src/coupling/exchange_bodies.cpp):
//  1. update_fluid_fraction: solid fraction phi from the spheres (ParticleKernel), smoothed
//     (Smoother, -coupling_smoothing_length), fluid fraction eps = 1 - phi;
//  2. sample_fluid: at every sphere the fluid fraction (kernel weights), the fluid velocity u_f
//     and the pressure gradient (-coupling_interpolation; the cell gradient of the fluid's
//     face balance, interpolation.hpp), then beta_p from the drag law
//     (-drag_model, include/talus/drag/drag_law.hpp) at the slip Reynolds number, held for the
//     step, and the buoyancy F_pres (-coupling_buoyancy, fluid_forces.hpp): -V_p grad p, or
//     Archimedes' -rho_f V_p g;
//  3. kick, on every DEM sub-step h: the velocity update of drag_integration.hpp,
//        v' = v + r(h/tau) (u_f - v) + s(h/tau) a h,   tau = m_eff / beta_p,
//        a = (F_other + F_pres) / m_eff + (m / m_eff) g,  m_eff = m + C_vm rho_f V_p
//     (virtual mass as added mass; its fluid-acceleration part is left out: quasi-steady
//     fluid), stable for any h / tau with the implicit or exponential scheme; the drag impulse
//     each sphere received, F_drag h, is accumulated;
//     the displaced liquid (-coupling_displacement implicit, default): u_f and grad p are the
//     last fluid step's answer to the particle velocity v_ref it saw: the sphere's MEAN
//     velocity over that step (its displacement / dt_f, which d(eps)/dt and the drag source
//     saw; of a clump's sphere, the body's mean velocity plus its mean angular velocity x the
//     sphere's present offset; kept in the body's row, dem::FluidStepMotion, so it moves with
//     the body through re-orderings, migration and checkpoints; v at sample_fluid for a body
//     that has not completed a fluid step, or with SphereView::motion empty). When
//     the grains of a region change velocity together, continuity (d(eps)/dt + div(eps u) = 0)
//     moves the liquid by -(phi / eps) dv at once and, where drag holds the liquid, its pore
//     pressure by eps dq = K dv / eps. Taken a fluid step late (explicit), a bed denser than
//     phi ~ 0.4 (phi/eps > 1 with Archimedes' buoyancy, phi (1 + eps) / eps^2 > 1 with -V grad p)
//     turns each step's motion into a larger opposite one: the drag alternates in sign and
//     grows (4.7x per step at phi = 0.58). Implicit: the particle's fluid force is
//        beta (u_f - v) + beta c_d (v_ref - v) + F_pres + beta c_p (v_ref - v),
//        c_d = phi / eps,  c_p = phi / eps^2 (with -V grad p, else 0),  phi, eps at the sphere,
//     i.e. drag beta (1 + c) toward u_eff = (u_f + c v_ref) / (1 + c), c = c_d + c_p, which
//     the drag integration takes implicitly: a collective motion relaxes to the mixture velocity
//     eps u_f + phi v_ref with coefficient beta / eps^2 (the consolidation drag of a bed).
//     Nothing changes where v = v_ref (steady states: settling, Ergun, Wen-Yu) or phi -> 0; the
//     cost: one grain changing velocity alone, against still neighbours, is damped as if they
//     all did (its transient then takes a few fluid steps instead of tau). Neither part goes
//     back to the fluid: the c_d part is the drag change the liquid's own response brings,
//     which the fluid produces itself through continuity and its implicit K (u^n - u^{n+1});
//     the c_p part is pore pressure (model A: not returned).
//     Two ways to get this wrong, both of which made the sheared Couette bed burst with -V grad
//     p (fluid force alternating in sign, growing ~1.6x per fluid step of 1.4e-2 s), while a
//     bed at rest stayed still: (i) v_ref = v at the step's END: the fluid's u_f, p answer the
//     MEAN velocity, so a sphere whose velocity changed within the step (a bed breathing on
//     its contacts, relaxing in about a fluid step) kept a lagged force beta c (v_end - v_mean);
//     (ii) returning the c_d part in S as well: the fluid then counted the displacement twice
//     and its pore pressure carried K c_d (v_mean - v_ref) / eps, felt by the spheres a step
//     later as -beta c_d^2 (v_mean - v_ref). Fixing (ii) alone only delayed the burst.
//     Covered by tests/cases/segregation.cmake (segregation_rest_*: before, the fluid force on
//     a bed at rest swung by +-13 buoyancies with archimedes and 10^5 with pressure_gradient;
//     segregation_sheared_*: the sheared bed with -V grad p stays within 0.95-1.15 buoyancies
//     and agrees with Archimedes');
//  4. exchange_fields: the momentum source per unit volume of eq. 5 as the exact reaction to
//     the impulses of beta (u_f - v), deposited with the kernel and smoothed,
//        S_c = - sum_p w_pc J_p / (V_cell dt_f),
//     and the implicit drag coefficient K_c = sum_p w_pc beta_p / V_cell. The fluid takes the
//     drag semi-implicitly as  S + K (u_f^n - u_f^{n+1})  in its momentum equation (per unit
//     volume, interstitial u_f): stable however stiff K is, and equal to S, the particles'
//     exact reaction, at u_f^{n+1} = u_f^n, so the exchange balances at steady state and to
//     O(dt_f) otherwise; S alone balances the particles' drag to round-off with the explicit
//     displacement (tested; with the implicit one the particles' c_d part is the fluid's K term).
//     When DEM migration reorders the spheres within a fluid step, deposit_impulses first
//     puts the impulses so far into the source at the spheres' places (nothing is lost).
//     That is -coupling_fluid_drag reaction (default). Its K (u^n - u^{n+1}) is the lumped
//     linearisation of the smoothed reaction, G W^T B W u (G the smoother, W the kernel's
//     gather, B = diag beta_p): their row sums agree, but where K varies over the smoothing
//     length (the bed surface) the explicit reaction and the implicit K act on different
//     cells, and above the bed, where G K is large and S small, K only adds the inertia dt K:
//     the liquid spins up (1 + dt K / rho) times too slowly, a time-step error that cost the
//     sheared Couette bed 95 % of its grain velocity at 1.4e-2 s (-79 % of its drag).
//     -coupling_fluid_drag implicit takes the drag fully implicitly in the fluid velocity:
//        S_c = - sum_p w_pc J_p / (V dt_f) + sum_p w_pc beta_p (W u^n)_p / V - K_c u^n_c,
//        K_c = sum_p w_pc beta_p / V,   neither smoothed,
//     so that the fluid's S + K (u^n - u^{n+1}) is sum_p w_pc beta_p (v_mean,p + (W u^n)_p -
//     u_f,p) / V - K_c u^{n+1}_c: the drag K (u_p - u^{n+1}) toward the grains' mean velocity
//     over the step, with no u^n left in it (no lag; the steady state is the same at any step).
//     The lumping term's cell sum is zero (W is the transpose of the deposit, both at the
//     spheres' present places), so S still sums to minus the particles' impulses to round-off.
//     It is not smoothed: G K would spread the bed's resistance over the clear liquid (about
//     0.5 K e^(-z/l) at a height z above the surface: 0.18 K at z = l, ~200x the viscous
//     term mu / h_f^2 of the Couette layer) and brake the flow there; the kernel (-coupling_void_fraction divided) already spreads a
//     sphere's drag over its volume. The fluid fraction is smoothed in both modes.
//     Covered by tests/cases/segregation.cmake (segregation_step_*: the sheared bed at 1.4e-2 s
//     reproduces the 8.75e-4 s run, first-order convergence). But it is another model than the
//     smoothed reaction: in the tiny sheared bed at 8.75e-4 s its grains move 5x slower at the
//     bed surface (u_x 5.6e-4 against 2.8e-3 m/s at 24.25 mm; drag -9 %): the paper's
//     smoothing of the exchange (2 d_s) spreads the grains' reaction up into the liquid, which
//     then drives the surface grains harder.
//     -coupling_fluid_drag reaction_local keeps the smoothed reaction S and its steady state
//     and takes K unsmoothed (no inertia above the bed): the paper's smoothed model at 4x the
//     step reaction needs. On the tiny sheared bed at 3.5e-3 s against reaction at 8.75e-4 s:
//     drag -0.4 %, grain kinetic energy -0.2 %, grain velocity within 2.3 % in every bin of the
//     surface layer (tests/cases/segregation.cmake, segregation_local_step_3.5e-3); at 1.4e-2 s
//     still drag -14 %, grain kinetic energy -38 % (reaction there: -78 %, -94 %). The Couette
//     case files use it at 3.5e-3 s. Smoothing K and the grains' velocity too and letting the
//     spheres feel G u (the adjoint pair: conservative, fully implicit, lag-free on the fluid
//     side) was tried and is another model again: drag on the tiny bed 10x the smoothed
//     reaction's, the bed moving as a plug, and still 16-19 % off its own small step.
//     -coupling_fluid_drag reaction_iterated keeps the paper's model and makes its implicit
//     part exact: the fluid gets S + G [K (u^n - u^{n+1})] (K unsmoothed inside G: backward
//     Euler of the smoothed reaction G [K (v - u)]), by retaking the fluid step with a lagged
//     correction solved by FGMRES over the takes (smoothed_implicit_drag.hpp; 11-17 takes per
//     step on the Couette bed at 7e-3 to 1.4e-2 s). On the tiny sheared bed against reaction at
//     8.75e-4 s: at 7e-3 s drag +1.0 %, grain kinetic energy +3.1 %, every surface bin within
//     1.3 %; at 1.4e-2 s (1.03e-2 s granted by the lid's CFL) drag -3.3 %, grain kinetic energy
//     -7.1 %, bins within 5.5 % (tests/cases/segregation.cmake, segregation_iterated_step_*).
// A drag law used out of range (particles larger than the averaging length, solid fraction
// above random close packing) is warned about once, naming the smoothing length or cell size
// that would be in range (regime.hpp); an explicit drag step above 2 tau is refused.
//
// Options: -drag_model, -coupling_drag_integration, -coupling_buoyancy,
// -coupling_virtual_mass_coefficient (from the drag part); -coupling_void_fraction*,
// -coupling_smoothing_length, -coupling_interpolation, -coupling_displacement,
// -coupling_fluid_drag reaction|implicit|reaction_local|reaction_iterated (this part; with
// reaction_iterated also -coupling_iterated_rtol, -coupling_iterated_max_takes).
// Covered by tests/unit/coupling_exchange_test.cpp (momentum balance to round-off; a sphere
// settling through the whole path reaches the Schiller-Naumann terminal velocity; explicit
// refusal); the per-body motion record through migration and checkpoints by
// tests/cases/parallel.cmake (coupled_ranks: 2 and 3 ranks against 1 within 1e-8) and
// tests/cases/restart.cmake (restart_fluidised_bed_other: another rank count within 1e-8).
#pragma once
#include <petscdmda.h>

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "talus/coupling/cell_layout.hpp"
#include "talus/coupling/drag_integration.hpp"
#include "talus/coupling/fluid_forces.hpp"
#include "talus/coupling/interpolation.hpp"
#include "talus/coupling/smoothed_implicit_drag.hpp"
#include "talus/coupling/smoothing.hpp"
#include "talus/coupling/void_fraction.hpp"
#include "talus/dem/particles.hpp"
#include "talus/drag/drag_law.hpp"

namespace talus::coupling {

// The owned spheres the exchange works on; spans of one entry per sphere.
struct SphereView {
  std::span<const Vec3> position;
  std::span<const PetscReal> radius;
  std::span<const PetscReal> mass;
  // dem::BodyFlag bits per sphere, or empty (all mobile). A frozen sphere (a fixed bed) keeps
  // its velocity and gives the fluid its steady drag beta_p (u_f - v) over every sub-step.
  std::span<const std::uint8_t> flags = {};
  // The coupling's record of the motion of the bodies these spheres belong to (one per owned
  // body, written by kick / kick_bodies and exchange_fields), or empty: then the implicit
  // displacement linearises about the velocity at sampling instead of the last step's mean.
  std::span<dem::FluidStepMotion> motion = {};
  // Per sphere, the index of its body in `motion` and `body_position` (the bodies' centres),
  // or both empty: sphere p is body p, a single sphere at its centre.
  std::span<const PetscInt> body = {};
  std::span<const Vec3> body_position = {};
  // Per sphere, or empty (all 1): the factor on the sphere's volume in the solid fraction, the
  // buoyancy and the added mass. The spheres of a clump overlap; each counts for its volume
  // times V_body / sum_j V_j, so the clump displaces its own volume (BodySpheres).
  std::span<const PetscReal> volume_share = {};
  std::size_t size() const { return position.size(); }
  bool frozen(std::size_t p) const { return !flags.empty() && (flags[p] & dem::kFrozen); }
  PetscReal share(std::size_t p) const { return volume_share.empty() ? 1.0 : volume_share[p]; }
  std::size_t body_of(std::size_t p) const { return body.empty() ? p : body[p]; }
};

// The owned spheres of a store whose owned bodies are all single spheres (sphere p belongs to
// body p; masses are the bodies'). A clump is an error here: stores with clumps are viewed by
// BodySpheres (body_spheres.hpp) and kicked by kick_bodies. Velocities to kick: the first
// store.owned_bodies() entries of store.bodies().velocity. Not const: the view writes the
// bodies' FluidStepMotion.
PetscErrorCode single_sphere_view(dem::ParticleStore &store, SphereView *view);

class MomentumExchange {
 public:
  MomentumExchange() = default;
  MomentumExchange(const MomentumExchange &) = delete;
  MomentumExchange &operator=(const MomentumExchange &) = delete;
  ~MomentumExchange();

  PetscErrorCode set_from_options(MPI_Comm comm);
  // Creates the dof-3 twin of the cell DMDA and the work vectors; sets up the smoother.
  PetscErrorCode setup(const CellLayout &layout);

  ParticleKernel &kernel() { return kernel_; }
  Smoother &smoother() { return smoother_; }
  FluidForces &forces() { return forces_; }
  DragIntegration &integration() { return integration_; }
  Interpolation &interpolation() { return interpolation_; }
  const drag::DragLaw &drag_law() const { return *drag_; }
  // With -coupling_fluid_drag reaction_iterated: the fluid step is retaken by
  // iterated_drag().solve with the scene's take (smoothed_implicit_drag.hpp); exchange_fields
  // then returns S and K as reaction_local.
  bool fluid_step_iterated() const { return fluid_drag_ == FluidDrag::reaction_iterated; }
  SmoothedImplicitDrag &iterated_drag() { return iterated_; }
  DM vector_dm() const { return vector_dm_; }  // dof 3, same layout as the cell DMDA

  // Step 1: fluid fraction into `fluid_fraction` (global, layout.dm) and its local copy.
  PetscErrorCode update_fluid_fraction(const SphereView &spheres, Vec fluid_fraction);
  // Restart: takes a checkpointed fluid fraction (the last update's) as its local copy instead
  // of depositing the spheres again, whose order the checkpoint changed: so the next sampling
  // is bit-identical to the uninterrupted run's.
  PetscErrorCode restore_fluid_fraction(Vec fluid_fraction);
  // Step 2. `velocity_local` (dof 3, vector_dm) and `pressure_local` (layout.dm) are ghosted
  // local vectors with up-to-date ghosts; `velocities` the spheres' current velocities;
  // `source_local` (dof 3, vector_dm, ghosted) the momentum source S the fluid step that made
  // the pressure took (Fluid::momentum_source), which the pressure gradient splits between
  // half cells (interpolation.hpp); nullptr: none.
  PetscErrorCode sample_fluid(const SphereView &spheres, std::span<const Vec3> velocities,
                              Vec velocity_local, Vec pressure_local, PetscReal fluid_density,
                              PetscReal fluid_viscosity, Vec source_local = nullptr);
  // Step 3, one DEM sub-step h; `other_force` (contacts, N) may be empty. Collective (the
  // explicit-scheme check).
  PetscErrorCode kick(const SphereView &spheres, PetscReal h, const Vec3 &gravity,
                      std::span<const Vec3> other_force, std::span<Vec3> velocities);
  // Step 3 for rigid bodies that may be clumps (src/coupling/exchange_bodies.cpp): `spheres`
  // are the owned spheres of the first `owned` bodies, in body order (BodySpheres), sampled
  // with their velocities v + omega x r. Each sphere's drag, pressure-gradient (or Archimedes')
  // force and added mass are summed to its body, as force and as torque r x F about the body's
  // centre; the body's velocity, angular momentum and angular velocity are advanced over h
  // (bodies.force: the contact force; the contact torque is the DEM's kick_rotation). How the
  // rotation is integrated: drag_integration.hpp, advance_rotation_under_drag. Collective.
  PetscErrorCode kick_bodies(const SphereView &spheres, dem::Bodies &bodies, PetscInt owned,
                             PetscReal h, const Vec3 &gravity);
  // Step 4: source (global, vector_dm) and coefficient (global, layout.dm); resets the impulses.
  // `velocity_local`: the fluid's cell velocity u^n (ghosted local vector of vector_dm), needed
  // with -coupling_fluid_drag implicit (else it may be nullptr).
  PetscErrorCode exchange_fields(const SphereView &spheres, PetscReal dt_fluid, Vec source,
                                 Vec coefficient, Vec velocity_local = nullptr);
  // Before the spheres are reordered or change rank within a fluid step (DEM migration):
  // deposits the reaction to the impulses accumulated so far at the spheres' present places
  // and zeroes them, so exchange_fields still returns the whole step's reaction. Call
  // sample_fluid again once the store is rebuilt (the per-sphere state is by local index; the
  // per-body motion record is in the bodies' rows and needs nothing).
  PetscErrorCode deposit_impulses(const SphereView &spheres);

  // Per sphere, from the last sample_fluid / kicks.
  std::span<const PetscReal> beta() const { return beta_; }
  std::span<const PetscReal> fluid_fraction_at_spheres() const { return eps_p_; }
  std::span<const Vec3> fluid_velocity_at_spheres() const { return u_f_; }
  std::span<const Vec3> pressure_force() const { return f_pres_; }
  std::span<const Vec3> drag_impulse() const { return impulse_; }
  // Sum of the drag impulses this rank's spheres received over the last completed fluid step
  // (the momentum the fluid must lose; for balance checks).
  const Vec3 &last_step_impulse() const { return last_step_impulse_; }
  // Sum of the impulses of every fluid force (drag and F_pres or Archimedes' buoyancy) on this
  // rank's spheres over the last completed fluid step (N s).
  const Vec3 &last_step_fluid_impulse() const { return last_step_fluid_impulse_; }

 private:
  PetscErrorCode destroy();
  void resize(std::size_t n);
  PetscErrorCode subtract_lumped_drag(Vec coefficient, Vec velocity_local, Vec source) const;

  CellLayout layout_;
  ParticleKernel kernel_;
  Smoother smoother_;
  FluidForces forces_;
  DragIntegration integration_ = DragIntegration::exponential;
  Interpolation interpolation_ = Interpolation::trilinear;
  std::unique_ptr<drag::DragLaw> drag_;
  std::string drag_name_;
  PetscReal rho_f_ = 0.0;
  bool warned_ = false;

  DM vector_dm_ = nullptr;
  Vec eps_local_ = nullptr, scalar_local_ = nullptr, vector_local_ = nullptr;
  Vec gradient_ = nullptr, gradient_local_ = nullptr;
  Vec reaction_local_ = nullptr;  // -sum J w / V_cell deposited so far this fluid step
  Vec3 step_impulse_ = Vec3::Zero(), last_step_impulse_ = Vec3::Zero();
  Vec3 step_fluid_impulse_ = Vec3::Zero(), last_step_fluid_impulse_ = Vec3::Zero();
  bool implicit_displacement_ = true;
  enum class FluidDrag { reaction, implicit, reaction_local, reaction_iterated };
  FluidDrag fluid_drag_ = FluidDrag::reaction;
  SmoothedImplicitDrag iterated_;  // with reaction_iterated only

  // Per-sphere work arrays (reused: no allocation once the count is stable).
  std::vector<PetscReal> beta_, eps_p_, reynolds_, diameter_, rho_, mu_, m_eff_, k_p_, scratch_;
  std::vector<PetscReal> c_drag_, c_pressure_, beta_eff_;
  std::vector<Vec3> u_f_, grad_p_, f_pres_, accel_, drag_force_, start_velocity_, impulse_;
  std::vector<Vec3> v_ref_, u_eff_;
  // Per body (kick_bodies): summed drag coefficient, effective mass, beta-weighted effective
  // fluid velocity, acceleration, drag force; mean angular velocity over the sub-step (world).
  std::vector<PetscReal> body_beta_, body_m_eff_;
  std::vector<Vec3> body_u_, body_accel_, body_drag_, body_omega_mean_;
  std::vector<RotationalModes> body_modes_;
  // The velocity of sphere p the last fluid step's u_f and grad p answer (v_ref), or
  // `sampled` if its body has no completed step on record.
  Vec3 reference_velocity(const SphereView &spheres, std::size_t p, const Vec3 &sampled) const;
  PetscLogEvent sample_event_ = 0, kick_event_ = 0, exchange_event_ = 0;
};

}  // namespace talus::coupling
