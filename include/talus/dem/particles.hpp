// The particle store of one rank: rigid bodies and the spheres they are made of, as
// structures of arrays (one std::vector per field), so hot loops stream through memory.
// No array ever holds the particles of all ranks.
//
// Layout (what issue 4, the parallel DEM, builds on):
//  - bodies [0, owned_bodies()) are owned by this rank; bodies after them are GHOST bodies,
//    copies of neighbouring ranks' bodies (only the fields contacts read are meaningful:
//    id, material, mass, position, velocity, angular velocity; force and torque accumulate
//    and are summed back to the owner by the parallel part).
//  - spheres [0, owned_spheres()) belong to owned bodies, in body order, each body's spheres
//    contiguous at [first_sphere, first_sphere + sphere_count); GHOST spheres are appended
//    after them and point (Spheres::body) at ghost bodies. A straddling clump may have only
//    some of its spheres as ghosts.
//  - a body's whole state is its row in `Bodies` (for_each_field visits every column, so
//    migration packs and unpacks it without a field list of its own); owned spheres are
//    derived from the body (template, diameter, position, orientation) and never migrate.
//  - the unresolved coupling's memory of each body's motion over fluid steps is a column too
//    (FluidStepMotion), so it travels with the body like the rest of its state;
//  - contact history is keyed by SphereKey (body id and sphere index in the template), which is
//    the same on every rank, so history can migrate with its body.
//
// Single-sphere bodies are the fast path: template 0 is always the sphere, and a body whose
// template has one sphere has its sphere at its centre with isotropic inertia.
//
// Rotational state: the orientation q maps body (principal) frame to world frame; angular
// momentum L is kept in the world frame (the integrator's primary variable, papers' eq. 5 in
// the body frame) and angular velocity omega in the world frame (what contacts read).
//
// Covered by tests/unit/dem_particles_test.cpp.
#pragma once
#include <petscsys.h>

#include <cstdint>
#include <span>
#include <vector>

#include "talus/core/petsc_compat.hpp"
#include "talus/dem/body_template.hpp"

namespace talus::dem {

// Body flags (bit set in Bodies::flags).
enum BodyFlag : std::uint8_t {
  kFrozen = 1u << 0,   // part of a fixed rough bed: never moves, still touches others
  kTracked = 1u << 1,  // counted by diagnostics (transport, tracking)
  // Equal principal moments (spheres), set by add_body: the integrator turns such a body about
  // omega = L / I in one piece, with no frame change (a flag, not a test of the three moments:
  // that test cost 2.5 % of a pour's instructions, three times per body and step).
  kIsotropic = 1u << 2,
};

// Globally unique key of a sphere, the same on every rank: body id and index in its template.
using SphereKey = std::uint64_t;
inline constexpr int kSphereKeyBits = 8;  // at most 256 spheres per template
inline SphereKey sphere_key(std::int64_t body_id, int local_index) {
  return (static_cast<SphereKey>(body_id) << kSphereKeyBits) | static_cast<SphereKey>(local_index);
}

// The unresolved coupling's record of a body's motion over fluid steps, for its implicit
// displacement (include/talus/coupling/exchange.hpp: the last step's mean velocity is the
// velocity the fluid answered). A column of Bodies rather than a table of the coupling's, so
// that migration, ghosts, checkpoints, the spatial sort and removal carry it with its body,
// which may change rank or place in the store within a fluid step. The DEM never reads it.
// Written by coupling::MomentumExchange (kick, kick_bodies: add; exchange_fields: close_step).
struct FluidStepMotion {
  Vec3 travel = Vec3::Zero();  // sum of h v over the sub-steps of the fluid step in progress (m)
  Vec3 turn = Vec3::Zero();    // sum of h omega over them (world frame, rad)
  PetscReal time = 0.0;        // sum of h (s)
  Vec3 mean_velocity = Vec3::Zero();          // travel / time of the last completed step
  Vec3 mean_angular_velocity = Vec3::Zero();  // turn / time of it
  PetscReal mean_over = 0.0;  // that step's time; 0: the body has not completed one yet

  void add(PetscReal h, const Vec3 &velocity, const Vec3 &angular_velocity) {
    travel += h * velocity, turn += h * angular_velocity, time += h;
  }
  // The step in progress becomes the last completed one (a body not moved in it has none).
  void close_step() {
    if (time > 0) mean_velocity = travel / time, mean_angular_velocity = turn / time;
    mean_over = time;
    travel = turn = Vec3::Zero();
    time = 0.0;
  }
};

struct Bodies {
  std::vector<std::int64_t> id;        // globally unique, never reused
  std::vector<std::int32_t> template_index;
  std::vector<std::int32_t> size_class;  // index into the insertion's size classes
  std::vector<std::int32_t> material;    // index into the MaterialTable
  std::vector<std::uint8_t> flags;       // BodyFlag bits
  std::vector<PetscReal> diameter;       // volume-equivalent diameter d (m)
  std::vector<PetscReal> mass;           // kg
  std::vector<Vec3> principal_moments;   // kg m^2, body frame
  std::vector<Vec3> position;            // centre of mass, world (m)
  std::vector<Vec3> velocity;            // m/s
  std::vector<Quat> orientation;         // unit quaternion, body -> world
  std::vector<Vec3> angular_momentum;    // world frame (kg m^2/s)
  std::vector<Vec3> angular_velocity;    // world frame (rad/s)
  std::vector<Vec3> force;               // accumulated this step, world (N)
  std::vector<Vec3> torque;              // about the centre of mass, world (N m)
  std::vector<PetscInt> first_sphere;    // owned bodies: index of the first sphere
  std::vector<std::int32_t> sphere_count;
  std::vector<FluidStepMotion> fluid_motion;  // the coupling's, see FluidStepMotion

  std::size_t size() const { return id.size(); }
  // Calls f(column) for every column, so resizing, compaction and migration packing cover
  // every field without a second list of them.
  template <class F>
  void for_each_field(F &&f) {
    f(id), f(template_index), f(size_class), f(material), f(flags), f(diameter), f(mass);
    f(principal_moments), f(position), f(velocity), f(orientation), f(angular_momentum);
    f(angular_velocity), f(force), f(torque), f(first_sphere), f(sphere_count), f(fluid_motion);
  }
};

struct Spheres {
  std::vector<PetscInt> body;          // index into Bodies (owned or ghost)
  std::vector<std::int32_t> local;     // index of this sphere in its body's template
  std::vector<Vec3> position;          // world (m)
  std::vector<PetscReal> radius;       // m
  std::vector<std::int32_t> material;  // copy of the body's material, for locality

  std::size_t size() const { return body.size(); }
  template <class F>
  void for_each_field(F &&f) {
    f(body), f(local), f(position), f(radius), f(material);
  }
};

// What a new owned body starts with; the store derives mass, moments and spheres.
struct NewBody {
  std::int64_t id = 0;
  std::int32_t template_index = 0;
  std::int32_t size_class = 0;
  std::int32_t material = 0;
  std::uint8_t flags = 0;
  PetscReal diameter = 0.0;
  PetscReal density = 0.0;  // kg/m^3, usually the material's
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Quat orientation = Quat::Identity();
  Vec3 angular_velocity = Vec3::Zero();  // world frame
};

class ParticleStore {
 public:
  // Template 0 is always BodyTemplate::sphere().
  ParticleStore();

  // Templates are added before bodies use them; returns the template index.
  std::int32_t add_template(BodyTemplate t);
  const std::vector<BodyTemplate> &templates() const { return templates_; }
  const BodyTemplate &body_template(std::int32_t index) const { return templates_[index]; }

  // Appends an owned body and its spheres. Ghosts must be cleared first (they sit after the
  // owned entries); an unknown template or a non-positive diameter or density is an error.
  PetscErrorCode add_body(const NewBody &b, PetscInt *index = nullptr);
  // Appends an owned body whose whole row is already known (migration, checkpoints): `fill`
  // writes every column of the new row `b` of `bodies`; the store derives only the body's
  // spheres (first_sphere and sphere_count are set afterwards), so mass, inertia, orientation
  // and velocities keep every bit. Ghosts must be cleared first; an unknown template is an
  // error. Covered by tests/mpi/parallel_migration_test.cpp and the checkpoint tests.
  template <class Fill>
  PetscErrorCode append_owned_row(Fill &&fill) {
    PetscFunctionBeginUser;
    PetscCheck(total_bodies() == owned_bodies_ && total_spheres() == owned_spheres_, PETSC_COMM_SELF,
               PETSC_ERR_ORDER, "Clear the ghost particles before adding owned bodies");
    const PetscInt b = total_bodies();
    bodies_.for_each_field([](auto &column) { column.emplace_back(); });
    fill(bodies_, b);
    PetscCheck(bodies_.template_index[b] >= 0 && bodies_.template_index[b] < (std::int32_t)templates_.size(),
               PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED,
               "Body %lld arrived with template %d but only %zu templates are defined",
               (long long)bodies_.id[b], (int)bodies_.template_index[b], templates_.size());
    append_spheres_of(b);
    owned_bodies_ = total_bodies();
    owned_spheres_ = total_spheres();
    ++layout_version_;
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  // Removes the owned bodies at `indices` (any order, no repeats), keeping the order of the
  // others, and rebuilds the owned spheres. Ghosts must be cleared first.
  PetscErrorCode remove_bodies(std::span<const PetscInt> indices);
  // Permutes the owned bodies so that old body order[k] becomes body k (order: a permutation
  // of [0, owned_bodies())) and rebuilds the owned spheres in the new order; ids, and with
  // them the contact history keys, are unchanged. Ghosts must be cleared first. Used to keep
  // bodies that are close in space close in memory.
  PetscErrorCode reorder_bodies(std::span<const PetscInt> order);
  // Recomputes world positions of owned spheres from body position and orientation.
  void update_owned_spheres();
  // The same for the spheres of owned body b alone.
  void update_spheres_of(PetscInt b);

  // Ghost bodies and spheres (filled by the parallel part), always after the owned ones.
  void clear_ghosts();
  PetscInt append_ghost_body();  // a zeroed row; the caller fills the fields contacts read
  PetscInt append_ghost_sphere(PetscInt body, std::int32_t local, const Vec3 &position,
                               PetscReal radius, std::int32_t material);

  PetscInt owned_bodies() const { return owned_bodies_; }
  PetscInt owned_spheres() const { return owned_spheres_; }
  PetscInt total_bodies() const { return static_cast<PetscInt>(bodies_.size()); }
  PetscInt total_spheres() const { return static_cast<PetscInt>(spheres_.size()); }
  // Largest sphere radius and largest body bounding radius among owned bodies (m).
  PetscReal max_sphere_radius() const;
  PetscReal max_bounding_radius() const;

  Bodies &bodies() { return bodies_; }
  const Bodies &bodies() const { return bodies_; }
  Spheres &spheres() { return spheres_; }
  const Spheres &spheres() const { return spheres_; }

  // Per owned body, derived from its row like its spheres (and like them not migrated): 1/m and,
  // for an isotropic body, 1/I of its equal principal moments (0 for the others). The kicks
  // multiply by them: the divisions were half of a kick's time (perf, 10,000-sphere pour).
  const PetscReal *inverse_masses() const { return inverse_mass_.data(); }
  const PetscReal *inverse_moments() const { return inverse_moment_.data(); }

  // Sets force and torque of every body (owned and ghost) from index `from` on to zero.
  void zero_forces(PetscInt from = 0);
  // Changes whenever bodies or spheres are added, removed or exchanged, so that index-based
  // caches (the neighbour list) know they must be rebuilt.
  std::uint64_t layout_version() const { return layout_version_; }
  // For a checkpoint without a halo rebuild (one-rank scenes): the caches rebuild at the next
  // step, as they do in the run restarted from it, so both stay bit-identical.
  void mark_layout_changed() { ++layout_version_; }

 private:
  void rebuild_owned_spheres();  // after removal: regenerates owned spheres from bodies
  void append_spheres_of(PetscInt body);  // and the inverse mass and moment

  std::vector<BodyTemplate> templates_;
  Bodies bodies_;
  Spheres spheres_;
  std::vector<PetscReal> inverse_mass_, inverse_moment_;  // of the owned bodies
  PetscInt owned_bodies_ = 0;
  PetscInt owned_spheres_ = 0;
  std::uint64_t layout_version_ = 0;
};

}  // namespace talus::dem
