// Contact model families of the DEM: the normal + tangential contact law (-dem_contact_model),
// rolling resistance (-dem_rolling_model) and cohesion (-dem_cohesion_model). Models are pure
// and batched: each maps a batch of contacts (geometry, relative motion, material pair, history)
// to forces, torques and updated history. Finding contacts, gathering the batch and applying
// the forces to bodies are written once (include/talus/dem/contact_pass.hpp, driven by
// DemSystem::compute_forces), never inside a model; a contact law without rolling and
// cohesion models runs them fused with its per-contact evaluation (ContactLaw::fused_pass).
//
// Sign conventions for contact k between sphere i and sphere (or wall) j:
//   normal[k]   unit vector from j to i; overlap[k] = r_i + r_j - |x_i - x_j| > 0
//   velocity[k] velocity of i minus velocity of j at the contact point (world)
//   force[k]    force on i (j receives -force[k]); torque_i/torque_j: extra torques (rolling)
//               about each sphere's centre, on top of the lever-arm torque of force[k].
// History (per contact, kept while the spheres touch and migrated with their bodies):
//   tangential[k] tangential spring displacement (m); rolling[k] rolling spring torque (N m).
//
// The lists of models are src/dem/contact/contact_models.def, rolling_models.def and
// cohesion_models.def; tests/unit/dem_contact_test.cpp walks every registered model.
#pragma once
#include <petscsys.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "talus/core/petsc_compat.hpp"
#include "talus/core/registry.hpp"
#include "talus/dem/body_template.hpp"
#include "talus/dem/lanes.hpp"
#include "talus/dem/materials.hpp"

namespace talus::dem {

struct ContactHistory {
  Vec3 tangential = Vec3::Zero();
  Vec3 rolling = Vec3::Zero();
};

// Structure of arrays of n contacts. Inputs are filled by the contact loop; models read them
// and write the outputs.
struct ContactBatch {
  // inputs
  std::vector<Vec3> normal;
  std::vector<PetscReal> overlap;
  std::vector<Vec3> velocity;
  std::vector<Vec3> omega_i, omega_j;        // angular velocities of the two bodies (world)
  std::vector<PetscReal> radius_i, radius_j;  // sphere radii (radius_j = 0 for a wall)
  std::vector<PetscReal> effective_radius;    // R* (1/R* = 1/r_i + 1/r_j; r_i for a wall)
  std::vector<PetscReal> effective_mass;      // m* (body masses; m_i for a wall)
  std::vector<PetscReal> rolling_inertia;     // I_r of the rolling pair (EPSD damping, kg m^2)
  std::vector<const PairProperties *> pair;
  // in/out
  std::vector<ContactHistory> history;
  // outputs
  std::vector<Vec3> force;
  std::vector<PetscReal> normal_force;      // repulsive normal force magnitude, >= 0 (N)
  std::vector<PetscReal> normal_stiffness;  // dF_n/d(overlap) (N/m), for rolling springs
  std::vector<Vec3> torque_i, torque_j;

  // Number of contacts in the batch. The columns may be longer: resize only grows them, so a
  // batch reused every step neither reallocates nor clears its storage (entries past a
  // previous size keep stale values until the contact loop writes them).
  std::size_t size() const { return count_; }
  void resize(std::size_t n);

 private:
  std::size_t count_ = 0;
};

// One contact as a contact law sees it (the inputs of a batch entry) and what the law returns
// for it (the outputs besides the history), in number type T: a double, or a packet of
// contacts in SIMD lanes (lanes.hpp); see ContactLaw in contact_pass.hpp.
template <class T>
struct ContactInput {
  lanes::Vector3<T> normal;
  T overlap;
  lanes::Vector3<T> velocity;
  T effective_radius, effective_mass;
};
template <class T>
struct ContactOutput {
  lanes::Vector3<T> force;
  T normal_force, normal_stiffness;
};

// A contact's springs (N/m) and dashpots (N s/m), normal and tangential (ContactModel::linearised).
struct LinearisedContact {
  PetscReal normal_stiffness, normal_damping, tangential_stiffness, tangential_damping;
};

struct ContactPass;  // contact_pass.hpp

// Normal and tangential force law with the Coulomb limit.
class ContactModel {
 public:
  virtual ~ContactModel() = default;
  virtual PetscErrorCode set_from_options(MPI_Comm comm) { return PETSC_SUCCESS; }
  // Sets force (normal + tangential), normal_force, normal_stiffness and history.tangential of every contact.
  virtual void compute(ContactBatch &batch, PetscReal dt) const = 0;
  // The whole contact pass in one loop (gather, law, application), for runs without rolling
  // resistance and cohesion: the same forces as compute() on the batch (contact_pass.hpp).
  virtual void fused_pass(ContactPass &pass, PetscReal dt) const = 0;
  // Duration of a head-on impact at relative speed `speed` for this pair, effective radius
  // and mass: what limits the time step (Hertz time for Hertzian laws, half the damped period
  // for linear springs).
  virtual PetscReal contact_time(const PairProperties &pair, PetscReal effective_radius,
                                 PetscReal effective_mass, PetscReal speed) const = 0;
  // The normal and tangential spring-dashpots of this law linearised at the deepest overlap of
  // a head-on elastic impact at `speed` (the impact whose duration contact_time gives):
  // stiffness dF/d(overlap) and dashpot, from which the step limit bounds the explicit
  // dashpot (include/talus/dem/dashpot_stability.hpp).
  virtual LinearisedContact linearised(const PairProperties &pair, PetscReal effective_radius,
                                       PetscReal effective_mass, PetscReal speed) const = 0;
  // Whether the stiffness follows from the elastic moduli at the true contact area, so that
  // elastic (Rayleigh) waves limit the step too; false for springs softer than the material.
  virtual bool rayleigh_limited() const = 0;
};

// Rolling resistance: adds torque_i / torque_j, may use history.rolling; runs after the
// contact model (it reads normal_force).
class RollingModel {
 public:
  virtual ~RollingModel() = default;
  virtual PetscErrorCode set_from_options(MPI_Comm comm) { return PETSC_SUCCESS; }
  virtual void compute(ContactBatch &batch, PetscReal dt) const = 0;
  // False for a model that never adds a torque (none): the contact loop then leaves the
  // rolling inputs (omega_i, omega_j, radius_i, radius_j, rolling_inertia) and the outputs
  // torque_i, torque_j of the batch untouched, which saves a third of its gather and scatter.
  virtual bool adds_torque() const { return true; }
};

// Cohesion: adds an attractive normal force; runs after the contact model.
class CohesionModel {
 public:
  virtual ~CohesionModel() = default;
  virtual PetscErrorCode set_from_options(MPI_Comm comm) { return PETSC_SUCCESS; }
  virtual void compute(ContactBatch &batch) const = 0;
  // False for a model that never adds a force (none): the contact pass may then skip the
  // batch (ContactModel::fused_pass).
  virtual bool adds_force() const { return true; }
};

using ContactModelRegistry = Registry<ContactModel>;
using RollingModelRegistry = Registry<RollingModel>;
using CohesionModelRegistry = Registry<CohesionModel>;
const ContactModelRegistry &contact_models();
const RollingModelRegistry &rolling_models();
const CohesionModelRegistry &cohesion_models();

// Tangential spring with history and the Coulomb limit, shared by the contact laws: rotates
// the stored displacement onto the current tangent plane (keeping its length), adds v_t dt,
// and compares the SPRING force k_t |xi| with the Coulomb limit mu |F_n| (Cundall & Strack
// 1979: spring and dashpot in parallel, in series with a slider):
//   sticking, k_t |xi| <= mu F_n:  F_t = -k_t xi - c_t v_t;
//   sliding,  k_t |xi| >  mu F_n:  xi <- xi mu F_n / (k_t |xi|), F_t = -k_t xi (|F_t| = mu F_n,
//                                  no dashpot while the slider moves).
// This is the rule of LIGGGHTS' tangential history model, the DEM code of the Couette paper
// (004, section 2); the centrifuge paper (003, after eq. 14) only says the tangential force is
// limited by mu_s F_n. Storing instead the limited spring + dashpot force as displacement
// (xi = -F_t / k_t) turns dashpot force into elastic energy that the spring gives back when
// the slip reverses: a bed with e = 0.05, mu = 0.6 then never came to rest (rms speed 5.4 mm/s;
// PourCheck.DampedFrictionalBedComesToRest). The independent RK4 reference of the impact checks
// (tests/verification/impact_reference.hpp) states the same rule.
// Written on number type T (lanes.hpp): the two branches are selects. Always inlined: it runs
// once per contact per step inside the models' loops, and a call there costs a tenth of the
// contact law.
TALUS_LANES_BEGIN
template <class T>
[[gnu::always_inline]] inline lanes::Vector3<T> tangential_spring_force(
    lanes::Vector3<T> *displacement, const lanes::Vector3<T> &normal,
    const lanes::Vector3<T> &tangential_velocity, T stiffness, T damping, T friction, T normal_force,
    PetscReal dt) {
  using lanes::select;
  const T one = lanes::broadcast<T>(1.0);
  // The contact plane turns with the bodies: project the stored displacement onto the current
  // plane and keep its length, so rotation alone neither creates nor destroys spring energy.
  lanes::Vector3<T> xi = *displacement - normal * normal.dot(*displacement);
  const T before2 = displacement->squared_norm(), after2 = xi.squared_norm();
  const auto projected = after2 > 0.0;
  xi = select(projected, xi * lanes::sqrt(before2 / select(projected, after2, one)), xi);
  xi += tangential_velocity * dt;
  const T limit = friction * normal_force;
  const T spring2 = stiffness * stiffness * xi.squared_norm();
  const auto sliding = spring2 > limit * limit;  // spring2 > 0 there
  const lanes::Vector3<T> slid = xi * (limit / lanes::sqrt(select(sliding, spring2, one)));
  *displacement = select(sliding, slid, xi);
  return select(sliding, -stiffness * slid, -stiffness * xi - damping * tangential_velocity);
}
TALUS_LANES_END

// Between the store's Eigen vectors and the laws' (the same three doubles).
inline lanes::Vector3<PetscReal> law_vector(const Vec3 &v) { return {v.x(), v.y(), v.z()}; }
inline Vec3 eigen_vector(const lanes::Vector3<PetscReal> &v) { return {v.x, v.y, v.z}; }

}  // namespace talus::dem
