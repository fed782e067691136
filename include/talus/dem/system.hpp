// The DEM of one rank: particles, materials, walls, the chosen contact / rolling / cohesion
// models, the neighbour list and the time step. One `step` is velocity Verlet: kick with the
// forces of the last evaluation, drift bodies and walls, refresh the neighbour list when
// stale, evaluate contact forces (the contact pass of contact_pass.hpp), kick again.
//
// Options (setup_from_options; materials and walls read their own, see materials.hpp and
// walls.hpp):
//   -dem_contact_model hertz_mindlin|linear_spring_dashpot   (src/dem/contact/*.def)
//   -dem_rolling_model none|constant_torque|epsd
//   -dem_cohesion_model none|linear
//   -dem_gravity gx,gy,gz (m/s^2)
//   -dem_skin_fraction   Verlet skin as a fraction of the smallest sphere radius
//   -dem_dt_contact_fraction  safe step as a fraction of the contact time of the stiffest
//                        contact (Hertz time, or half the damped period of a linear spring)
//   -dem_dt_rayleigh_fraction safe step as a fraction of the Rayleigh time (Hertzian models)
//   -dem_dt_reference_speed   lowest impact speed used for the Hertz time (m/s)
//   -dem_dt_dashpot_contacts  contacts z per body assumed by the dashpot's stability bound (1.5)
//   -dem_sort_interval   neighbour-list builds between re-orderings of the owned bodies in
//                        memory by grid cell (0: never; default 1, at every build, which a
//                        restart reproduces exactly). Body indices change then (ids do not;
//                        layout_version() changes): hold bodies by id across steps.
// Time-step limits: Rayleigh time T_R = pi r sqrt(rho/G) / (0.1631 nu + 0.8766) of the
// smallest sphere; Hertz time t_H = 2.868 (m*^2/(R* E*^2 v))^(1/5) (centrifuge paper eq. 22).
// Explicit dashpot: the stable step of the normal and the tangential spring-dashpot of the
// most damped pair, dt_c(z) of include/talus/dem/dashpot_stability.hpp, at the overlap of the
// Hertz time's impact (see step_limit in src/dem/system.cpp).
// A step above the safe limit is refused with the limit and these options in the message.
// Log events: DEMContact, DEMIntegrate (and DEMNeighbor in the neighbour list).
// Tests: tests/unit/dem_system_test.cpp, tests/unit/dem_contact_test.cpp.
#pragma once
#include <petscsys.h>

#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "talus/core/petsc_compat.hpp"
#include "talus/dem/contact_model.hpp"
#include "talus/dem/contact_pass.hpp"
#include "talus/dem/history_attachment.hpp"
#include "talus/dem/integrator.hpp"
#include "talus/dem/materials.hpp"
#include "talus/dem/neighbor_list.hpp"
#include "talus/dem/particles.hpp"
#include "talus/dem/walls.hpp"

namespace talus::dem {

struct StepLimitInfo {
  // Which bound sets dt: a fraction of the contact time or of the Rayleigh time, or the
  // stability of the normal or tangential dashpot.
  enum class Bound { contact_time, rayleigh_time, normal_dashpot, tangential_dashpot };
  PetscReal dt = PETSC_MAX_REAL;  // the safe limit
  PetscReal contact_time = PETSC_MAX_REAL, rayleigh_time = PETSC_MAX_REAL;
  PetscReal dashpot_step = PETSC_MAX_REAL;  // dt_c(z) of the binding pair's dashpots
  std::string pair;  // "particle-wall"
  PetscReal radius = 0.0, speed = 0.0;
  Bound binds = Bound::contact_time;
  // What binds and the option that overrides it, e.g. "DEM Rayleigh time (raise
  // -dem_dt_rayleigh_fraction to override)".
  const char *reason() const;
};

class DemSystem {
 public:
  PetscErrorCode setup_from_options(MPI_Comm comm);

  ParticleStore &particles() { return particles_; }
  const ParticleStore &particles() const { return particles_; }
  MaterialTable &materials() { return materials_; }
  const MaterialTable &materials() const { return materials_; }
  std::vector<std::unique_ptr<Wall>> &walls() { return walls_; }
  const ContactModel &contact_model() const { return *contact_; }
  const Vec3 &gravity() const { return gravity_; }
  void set_gravity(const Vec3 &g) { gravity_ = g; }

  // Advances by dt; refuses a dt above the safe limit of the current state.
  PetscErrorCode step(PetscReal dt);
  // The safe DEM step of the current state (collective over the DEM's communicator).
  PetscErrorCode stable_step(StepLimitInfo *info);
  // Evaluates contact forces into bodies' force and torque (zeroed first). `dt` advances
  // the tangential and rolling springs (0: evaluate without advancing them).
  PetscErrorCode compute_forces(PetscReal dt);

  // Parallel runs: `after_drift(rebuild)` runs once bodies have moved, before contacts are
  // evaluated: with rebuild true it migrates bodies and builds a new halo (the neighbour list
  // then rebuilds because the layout changed), else it refreshes the ghosts; `after_forces`
  // runs after every contact pass (reverse sum of ghost forces). Both unset: one rank, no
  // periodic images.
  // The rebuild decision is global and costs no message of its own: before the drift every
  // rank bounds how far its spheres will have moved (NeighborList::margin - drift_bound), and
  // the minimum over ranks travels in the reduction of the step limit that step() does
  // anyway; rebuild is true on every rank when some sphere could pass skin/2 or some rank's
  // layout changed. Should a rank find its list stale after a refresh, the bound was wrong and
  // the run stops (a bug, never a missed contact).
  // `before_reorder` (optional) runs on a rebuild step before anything reorders the store,
  // the spatial sort (-dem_sort_interval) included: a coupling that keeps per-sphere state by
  // store index (drag impulses, travel) hands it over there, while indices still name the
  // spheres it was accumulated for.
  using DriftHook = std::function<PetscErrorCode(bool rebuild)>;
  using Hook = std::function<PetscErrorCode()>;
  void set_exchange(DriftHook after_drift, Hook after_forces, Hook before_reorder = {}) {
    after_drift_ = std::move(after_drift);
    after_forces_ = std::move(after_forces);
    before_reorder_ = std::move(before_reorder);
  }
  // The Verlet skin: -dem_skin_fraction times the smallest sphere radius of ALL ranks (known
  // after stable_step(); 0 before any sphere exists), so every rank builds with one skin.
  PetscReal skin() const { return skin_fraction_ * (min_radius_ == PETSC_MAX_REAL ? 0.0 : min_radius_); }
  // A restarted run whose body rows hold the forces of the last evaluation (checkpoints
  // carry them): the next step kicks with them instead of re-evaluating at dt = 0, so the
  // continued run is bit-identical to the uninterrupted one.
  void forces_restored() { forces_ready_ = true; }
  // Coupled runs: `kick(h)` replaces v += h (F/m + g) of the owned bodies in both half-kicks
  // (h = dt/2, bodies' force holding the contact force of the last evaluation). It must apply
  // gravity itself (this system's gravity is then not applied) and leave frozen bodies alone.
  // The angular momentum is still kicked here. Unset: plain velocity Verlet.
  using Kick = std::function<PetscErrorCode(PetscReal h)>;
  void set_velocity_kick(Kick kick) { velocity_kick_ = std::move(kick); }
  // Checkpoints: the neighbour-list builds left before the next re-ordering
  // (-dem_sort_interval) and every wall's position and velocity (moving walls, lids), as
  // words; restore refuses another number of walls. Both call right after a halo rebuild
  // (dem_checkpoint.hpp), the same on every rank.
  std::vector<PetscReal> checkpoint_words() const;
  PetscErrorCode restore_checkpoint_words(std::span<const PetscReal> words);
  std::size_t checkpoint_word_count() const { return 2 + 6 * walls_.size(); }
  // The contact history, for migration and checkpoints.
  parallel::BodyAttachment &contact_history() { return history_; }

  const ContactStats &contact_stats() const { return stats_; }
  const NeighborList &neighbors() const { return neighbors_; }
  // Translational + rotational kinetic energy, momentum and largest speed of the owned bodies
  // (this rank only). After a plain velocity-Verlet step they are the sums its second half-kick
  // took (kick_sums), while the store's layout is unchanged (insertion, removal, migration and
  // restarts change it); else, and after a coupled step (the coupling kicks), one pass over the
  // bodies. Between steps the velocities of existing bodies change only with the layout: code
  // that writes them there must change it too (ParticleStore::mark_layout_changed).
  using BodySums = MotionSums;
  BodySums body_sums() const;
  PetscReal kinetic_energy() const { return body_sums().kinetic_energy; }

 private:
  PetscErrorCode refresh_neighbors();
  // With rolling resistance or cohesion the contact pass works through the candidates in
  // chunks of kContactChunk: gather the touching ones of a chunk into the batch, run the
  // models on it, apply its forces. The batch (some 200 bytes a contact) then stays in the
  // first-level caches instead of streaming megabytes through memory, and the forces are
  // summed in candidate order as an unchunked (or the fused) pass would. gather_* return the
  // number of contacts gathered. Without them the law's fused pass runs instead.
  static constexpr std::size_t kContactChunk = 256;
  std::size_t gather_pairs(std::size_t begin, std::size_t end, bool rolling);
  std::size_t gather_walls(std::size_t begin, std::size_t end, bool rolling);
  void batch_entry(std::size_t n, const ContactGeometry &c, const PairProperties &pair,
                   const ContactHistory &history, PetscInt candidate, PetscReal radius_i,
                   PetscReal radius_j, bool rolling);
  void apply_contacts(std::size_t n, bool walls, bool rolling, PetscReal dt);
  // Orders the owned bodies by cell (ghosts are cleared: call only when every list rebuilds).
  PetscErrorCode sort_bodies();
  // The step limit for this rank's largest body speed `vmax`, reduced over ranks together
  // with `room` (how far the coming drift may still go before a neighbour list is stale):
  // *rebuild is true on every rank when the smallest room is negative.
  PetscErrorCode step_limit(PetscReal vmax, PetscReal room, StepLimitInfo *info, bool *rebuild);
  PetscReal max_speed() const;       // of owned bodies
  PetscReal max_wall_speed() const;

  MPI_Comm comm_ = MPI_COMM_NULL;
  ParticleStore particles_;
  MaterialTable materials_;
  std::vector<std::unique_ptr<Wall>> walls_;
  std::unique_ptr<ContactModel> contact_;
  std::unique_ptr<RollingModel> rolling_;
  std::unique_ptr<CohesionModel> cohesion_;
  NeighborList neighbors_;
  ContactHistoryAttachment history_{neighbors_};
  DriftHook after_drift_;
  Hook after_forces_, before_reorder_;
  Kick velocity_kick_;
  PetscReal min_radius_ = PETSC_MAX_REAL;  // smallest sphere radius of all ranks
  ContactBatch batch_;
  // Parallel to batch_: each entry's geometry (bodies, lever arms) and candidate index (pair
  // or wall list).
  std::vector<ContactGeometry> geometry_;
  std::vector<PetscInt> candidate_;
  ContactStats stats_;
  bool owned_forces_zeroed_ = false;  // by kick_drift_place, for the next contact pass
  // The cache of body_sums: valid when motion_valid_ and the layout is still motion_layout_.
  MotionSums motion_;
  std::uint64_t motion_layout_ = 0;
  bool motion_valid_ = false;
  Vec3 gravity_ = Vec3(0, 0, -9.81);
  PetscReal skin_fraction_ = 0.5;
  PetscReal contact_fraction_ = 0.2;
  PetscReal rayleigh_fraction_ = 1.0;
  PetscReal reference_speed_ = 1.0;
  PetscReal dashpot_contacts_ = 1.5;
  bool forces_ready_ = false;
  // Set by step() when it has just found the list fresh for the current positions, so the
  // contact pass that follows need not scan them again; consumed by refresh_neighbors().
  bool list_known_fresh_ = false;
  PetscInt sort_interval_ = 1, next_sort_build_ = 0;
  CellGrid sort_grid_;
  std::vector<PetscInt> sort_members_;
  // Cache of the step limit's per-material smallest radius and masses (this rank's), and the
  // store layout it was computed for.
  // Smallest effective masses of a body's contacts, normal and tangential: m / mobility
  // (contact_mobility; m and 2/7 m for a single sphere, whose contact point moves with its spin).
  std::vector<PetscReal> limit_radius_, limit_mass_, limit_normal_mass_, limit_tangential_mass_;
  // Per template and sphere: m times the largest motion of a contact point of the sphere under
  // a unit normal and tangential force, an upper bound from the principal moments (src/dem/system.cpp).
  struct ContactMobility {
    PetscReal normal, tangential;
  };
  const ContactMobility &contact_mobility(std::int32_t template_index, std::int32_t sphere);
  std::vector<std::vector<ContactMobility>> mobility_;
  std::uint64_t limit_layout_ = ~std::uint64_t(0);
  std::vector<PetscReal> limit_reduce_;
  // The last limit step_limit worked out and what it was worked out from (limit_inputs_): the
  // reduced minima, the impact speed, the material table's version and the walls' materials.
  std::vector<PetscReal> limit_inputs_, limit_key_;
  StepLimitInfo limit_info_;
  PetscLogEvent contact_event_ = -1, integrate_event_ = -1;
};

}  // namespace talus::dem
