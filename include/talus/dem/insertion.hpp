// Putting bodies into a DEM run and building beds: random non-overlapping bodies in a box from
// a grading curve (size classes with mass fractions) and a mix of shapes, random orientations,
// in repeated batches ("the channel was made by dropping a set of particles with the size
// distribution randomly and repeatedly", paper 000 sec. 3); a continuous feed of N bodies per
// second through an inlet box (the centrifuge's 80,000-100,000 particles/s, paper 003); and a
// frozen bed below a height (a fixed rough bottom).
//
// Sizes: a class of volume-equivalent diameter d_i and mass fraction f_i gets the number
// fraction n_i = (f_i / d_i^3) / sum_j (f_j / d_j^3) (every template has the volume pi/6 d^3,
// whatever its shape). Classes are dealt by largest deficit (the class whose count lags its
// share most comes next), so every batch follows the grading curve as closely as its count
// allows, and a batch places its largest bodies first (random small bodies would leave no hole
// for a large one); shapes are drawn at random with their number fractions.
// Placement: a body's centre is drawn uniformly in the box shrunk by its bounding radius (the
// whole body inside, like LIGGGHTS' all_in) with a uniform orientation, and accepted when none
// of its spheres overlaps a sphere of another body (bodies already there included; a clump is
// tested sphere by sphere, not by its bounding sphere, so elongated and flat shapes pack as
// densely as they can); rejection slightly favours orientations that fit in dense batches; a batch of n bodies may draw
// n * -dem_insert_max_attempts positions in all (the budget of LIGGGHTS' insert/pack), so the
// last bodies of a dense batch use the draws the first ones did not need.
// Parallel layout, with no gather of particles: attempt a of body k of a batch draws its
// numbers from a counter-based stream keyed by (batch, k, a), so every rank knows every
// candidate; each rank tests windows of candidates against its own spheres, one reduction per
// round ORs the verdicts, and every rank then accepts the same bodies in order against the
// batch's own (body k takes its first attempt free of the existing spheres and of bodies
// 0..k-1: a result independent of the number of ranks). Each rank keeps the bodies it owns
// (set_owner; by default rank 0 owns all) and body ids are the same everywhere.
//
// Options:
//   -dem_size_diameters d1,d2,...      volume-equivalent diameters of the size classes (m)
//   -dem_size_mass_fractions f1,f2,... their mass fractions (sum 1)
//   -dem_shapes sphere|file,...        templates: `sphere` or shape files (cases/shapes/README.md;
//                                      ${TALUS_DIR} and other ${VAR} are expanded)
//   -dem_shape_number_fractions p,...  number fractions of the shapes (sum 1)
//   -dem_insert_box x0,y0,z0,x1,y1,z1  batch insertion box (absent: no batches)
//   -dem_insert_count N, -dem_insert_batches K, -dem_insert_start t0, -dem_insert_interval dt
//   -dem_insert_velocity vx,vy,vz      initial velocity of batch bodies
//   -dem_insert_max_attempts M         draws per body (on average over the batch)
//   -dem_insert_allow_partial          a batch that cannot place all its bodies only warns
//   -dem_insert_seed S                 seed of the random numbers
//   -dem_feed_rate R                   bodies per second through -dem_feed_box (0: no feed)
//   -dem_feed_box ..., -dem_feed_velocity ...
//   -dem_freeze_below z, -dem_freeze_time t   freeze bodies whose centre is below z at time t
// Periodic axes (set_periodic): a candidate is also tested against the periodic images of the
// spheres already there and of the bodies placed before it in its batch, so no body overlaps
// another across a periodic side.
// Tests: tests/unit/insertion_test.cpp (no overlaps, grading, orientations, seed and state
// round trip, feed rate, freezing, bad options, periodic images), the pour case (tests/cases/pour.cmake).
#pragma once
#include <petscsys.h>

#include <array>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "talus/core/petsc_compat.hpp"
#include "talus/dem/mass_properties.hpp"
#include "talus/dem/particles.hpp"
#include "talus/dem/random.hpp"

namespace talus::dem {

// An axis-aligned box; a default box is empty.
struct Box {
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
  bool empty() const { return !(hi.array() > lo.array()).all(); }
  bool contains(const Vec3 &x) const {
    return (x.array() >= lo.array()).all() && (x.array() <= hi.array()).all();
  }
  PetscReal volume() const { return empty() ? 0.0 : (hi - lo).prod(); }
};

// Reads a box option "x0,y0,z0,x1,y1,z1" (an absent option leaves `box` as it is); a box with
// x1 <= x0 (or y, z) is an error naming the option.
PetscErrorCode read_box(PetscOptionItems *PetscOptionsObject, const char *name, const char *help,
                        Box *box, PetscBool *set = nullptr);

// The grading curve.
struct SizeDistribution {
  std::vector<PetscReal> diameters;
  std::vector<PetscReal> mass_fractions;
  std::vector<PetscReal> number_fractions;  // derived
  // Checks (equal lengths, d > 0, f >= 0, sum f = 1 within 1e-6) and derives number fractions.
  PetscErrorCode set(MPI_Comm comm, std::vector<PetscReal> d, std::vector<PetscReal> f);
  std::size_t size() const { return diameters.size(); }
};

class Insertion {
 public:
  // Reads the options above and loads the shape templates into `store`; new bodies get the
  // material index `material` (of the scene's MaterialTable) and its density (kg/m^3).
  PetscErrorCode setup(MPI_Comm comm, ParticleStore *store, std::int32_t material,
                       PetscReal density);
  // Batches due and the feed owed in [t, t + dt), and the freezing at -dem_freeze_time.
  // Call at the start of a step, with ghosts cleared. Collective.
  PetscErrorCode step(ParticleStore *store, PetscReal t, PetscReal dt);
  // Whether step(t, dt) will insert, feed or freeze anything (the same on every rank): a
  // parallel scene clears its ghosts before such a step and rebuilds its halo after it.
  bool due(PetscReal t, PetscReal dt) const;
  // Places up to `count` bodies in `region` with `velocity`; `placed` (same on all ranks) says
  // how many fitted. Collective.
  PetscErrorCode insert(ParticleStore *store, const Box &region, PetscInt count,
                        const Vec3 &velocity, PetscInt *placed);
  // Marks owned bodies whose centre is below z as frozen (kFrozen, at rest); returns the
  // global count. Collective.
  PetscErrorCode freeze_below(ParticleStore *store, PetscReal z, PetscInt *frozen);

  // A rank keeps the new bodies for which owns(position) is true (exactly one rank must).
  void set_owner(std::function<bool(const Vec3 &)> owns) { owns_ = std::move(owns); }
  // Periodic axes of the domain, whose box spans one period along each. Default: none.
  void set_periodic(const std::array<bool, 3> &periodic, const Box &domain) {
    periodic_ = periodic;
    period_ = domain.hi - domain.lo;
  }

  PetscInt inserted() const { return inserted_; }       // bodies placed so far (global)
  PetscReal feed_pending() const { return feed_owed_; }  // feed bodies owed but not yet placed
  const SizeDistribution &sizes() const { return sizes_; }
  const std::vector<std::int32_t> &shape_templates() const { return shape_templates_; }
  std::int32_t body_material() const { return material_; }
  // Largest bounding radius of any body the distribution can make (m).
  PetscReal max_bounding_radius() const { return max_bounding_radius_; }
  Random &random() { return random_; }
  std::int64_t next_id() const { return next_id_; }

  // Checkpoint: everything a continued run needs besides the bodies themselves, the same on
  // every rank: the random state (text) and the counters (next id, bodies placed, batches done,
  // feed owed, frozen flag, bodies placed per class), as numbers exact in a PetscReal.
  std::string random_state() const { return random_.state(); }
  std::vector<PetscReal> counters() const;
  // Restores both; counters of another grading curve or a malformed state is an error.
  PetscErrorCode restore(const std::string &random_state, std::span<const PetscReal> counters);

 private:
  // The size classes of the next `count` bodies (largest deficit first), largest bodies first.
  std::vector<std::int32_t> plan_classes(PetscInt count) const;
  // The shape of a body from a uniform number u in [0, 1) (by their number fractions).
  std::int32_t shape_of(double u) const;

  MPI_Comm comm_ = MPI_COMM_NULL;
  MassPropertyOptions mass_options_;
  SizeDistribution sizes_;
  std::vector<std::int32_t> shape_templates_;
  std::vector<PetscReal> shape_fractions_;
  std::vector<PetscReal> shape_bounding_radius_;  // at unit diameter
  std::vector<PetscInt> class_counts_;            // bodies placed per class (global)
  std::int32_t material_ = 0;
  PetscReal density_ = 0.0;
  PetscReal max_bounding_radius_ = 0.0;
  PetscReal min_sphere_radius_ = 0.0, max_sphere_radius_ = 0.0;

  Box batch_box_;
  PetscInt batch_count_ = 0, batches_ = 1, batches_done_ = 0;
  PetscReal batch_start_ = 0.0, batch_interval_ = 0.0;
  Vec3 batch_velocity_ = Vec3::Zero();
  PetscInt max_attempts_ = 500;
  PetscBool allow_partial_ = PETSC_FALSE;

  Box feed_box_;
  PetscReal feed_rate_ = 0.0, feed_owed_ = 0.0;
  Vec3 feed_velocity_ = Vec3::Zero();

  PetscReal freeze_height_ = PETSC_MIN_REAL, freeze_time_ = 0.0;
  bool frozen_done_ = false;

  Random random_;
  std::function<bool(const Vec3 &)> owns_;
  std::array<bool, 3> periodic_{false, false, false};
  Vec3 period_ = Vec3::Zero();
  std::int64_t next_id_ = 0;
  PetscInt inserted_ = 0;
};

}  // namespace talus::dem
