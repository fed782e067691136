// The DEM step, the contact loop and the time-step limit (see include/talus/dem/system.hpp).
#include "talus/dem/system.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

#include "talus/core/log.hpp"
#include "talus/core/options.hpp"
#include "talus/dem/dashpot_stability.hpp"
#include "talus/dem/integrator.hpp"

namespace talus::dem {

PetscErrorCode DemSystem::setup_from_options(MPI_Comm comm) {
  std::string contact = "hertz_mindlin", rolling = "none", cohesion = "none";
  PetscReal g[3] = {gravity_.x(), gravity_.y(), gravity_.z()};
  const PetscReal g_default[3] = {0, 0, -9.81};
  PetscFunctionBeginUser;
  comm_ = comm;
  PetscCall(log::event("DEMContact", &contact_event_));
  PetscCall(log::event("DEMIntegrate", &integrate_event_));
  PetscCall(materials_.from_options(comm));
  PetscOptionsBegin(comm, "", "DEM", "");
  PetscCall(opt::choice(PetscOptionsObject, "-dem_contact_model", "Contact law",
                        contact_models().names(), contact, &contact));
  PetscCall(opt::choice(PetscOptionsObject, "-dem_rolling_model", "Rolling resistance",
                        rolling_models().names(), rolling, &rolling));
  PetscCall(opt::choice(PetscOptionsObject, "-dem_cohesion_model", "Cohesion",
                        cohesion_models().names(), cohesion, &cohesion));
  PetscCall(opt::real_list(PetscOptionsObject, "-dem_gravity", "Gravity (m/s^2)", g_default, g));
  PetscCall(opt::real(PetscOptionsObject, "-dem_skin_fraction",
                      "Verlet skin as a fraction of the smallest sphere radius", skin_fraction_,
                      &skin_fraction_, opt::Positive));
  PetscCall(opt::real(PetscOptionsObject, "-dem_dt_contact_fraction",
                      "Safe DEM step as a fraction of the stiffest contact's duration",
                      contact_fraction_, &contact_fraction_, opt::Positive));
  PetscCall(opt::real(PetscOptionsObject, "-dem_dt_rayleigh_fraction",
                      "Safe DEM step as a fraction of the Rayleigh time (Hertzian models)",
                      rayleigh_fraction_, &rayleigh_fraction_, opt::Positive));
  PetscCall(opt::real(PetscOptionsObject, "-dem_dt_reference_speed",
                      "Lowest impact speed for the Hertz contact time of the step limit (m/s)",
                      reference_speed_, &reference_speed_, opt::Positive));
  PetscCall(opt::real(PetscOptionsObject, "-dem_dt_dashpot_contacts",
                      "Contacts per body assumed by the stability bound of the explicit dashpot",
                      dashpot_contacts_, &dashpot_contacts_, opt::Positive));
  PetscCall(opt::integer(PetscOptionsObject, "-dem_sort_interval",
                         "Neighbour-list builds between spatial re-orderings of the bodies in "
                         "memory (0: never; 1, every build, keeps restarts bit-identical)",
                         sort_interval_, &sort_interval_, 0));
  PetscOptionsEnd();
  gravity_ = Vec3(g[0], g[1], g[2]);
  PetscCall(contact_models().create(comm, contact, &contact_));
  PetscCall(rolling_models().create(comm, rolling, &rolling_));
  PetscCall(cohesion_models().create(comm, cohesion, &cohesion_));
  PetscCall(contact_->set_from_options(comm));
  PetscCall(rolling_->set_from_options(comm));
  PetscCall(cohesion_->set_from_options(comm));
  PetscCall(read_walls(comm, materials_, &walls_));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode DemSystem::sort_bodies() {
  PetscFunctionBeginUser;
  // The per-material minima of the step limit do not depend on the bodies' order (nor on the
  // ghosts): still current after the re-ordering if they are now.
  const bool limits_current = limit_layout_ == particles_.layout_version();
  particles_.clear_ghosts();
  const Bodies &b = particles_.bodies();
  sort_members_.resize(particles_.owned_bodies());
  for (PetscInt i = 0; i < particles_.owned_bodies(); ++i) sort_members_[i] = i;
  // Cells of the largest body's reach: bodies of one cell are contact candidates of each other.
  sort_grid_.build(b.position, sort_members_, 2.0 * particles_.max_bounding_radius() + skin());
  PetscCall(particles_.reorder_bodies(sort_grid_.items));
  if (limits_current) limit_layout_ = particles_.layout_version();
  next_sort_build_ = neighbors_.builds() + sort_interval_;
  PetscFunctionReturn(PETSC_SUCCESS);
}

std::vector<PetscReal> DemSystem::checkpoint_words() const {
  std::vector<PetscReal> words{static_cast<PetscReal>(next_sort_build_ - neighbors_.builds()),
                               static_cast<PetscReal>(walls_.size())};
  for (const auto &w : walls_)
    for (const Vec3 &v : {w->origin(), w->velocity()}) words.insert(words.end(), v.data(), v.data() + 3);
  return words;
}

PetscErrorCode DemSystem::restore_checkpoint_words(std::span<const PetscReal> words) {
  PetscFunctionBeginUser;
  PetscCheck(words.size() == checkpoint_word_count() && words[1] == static_cast<PetscReal>(walls_.size()),
             comm_, PETSC_ERR_FILE_UNEXPECTED,
             "The checkpoint holds %g DEM walls, this run has %zu (-dem_walls and the scene's "
             "walls); restart with the options of the checkpointed run.",
             words.size() > 1 ? (double)words[1] : 0.0, walls_.size());
  next_sort_build_ = neighbors_.builds() + static_cast<PetscInt>(words[0]);
  for (std::size_t k = 0; k < walls_.size(); ++k) {
    const PetscReal *w = words.data() + 2 + 6 * k;
    walls_[k]->set_motion(Vec3(w[0], w[1], w[2]), Vec3(w[3], w[4], w[5]));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode DemSystem::refresh_neighbors() {
  PetscFunctionBeginUser;
  if (!list_known_fresh_ && neighbors_.stale(particles_, walls_))
    PetscCall(neighbors_.build(particles_, walls_, skin()));
  list_known_fresh_ = false;
  PetscFunctionReturn(PETSC_SUCCESS);
}

// Copies the contact's geometry into batch entry n (the rolling inputs only when a rolling
// model reads them).
void DemSystem::batch_entry(std::size_t n, const ContactGeometry &c, const PairProperties &pair,
                            const ContactHistory &history, PetscInt candidate, PetscReal radius_i,
                            PetscReal radius_j, bool rolling) {
  geometry_[n] = c;
  batch_.normal[n] = c.normal;
  batch_.overlap[n] = c.overlap;
  batch_.velocity[n] = c.velocity;
  batch_.effective_radius[n] = c.effective_radius;
  batch_.effective_mass[n] = c.effective_mass;
  batch_.pair[n] = &pair;
  batch_.history[n] = history;
  candidate_[n] = candidate;
  if (!rolling) return;
  const Bodies &b = particles_.bodies();
  batch_.omega_i[n] = b.angular_velocity[c.body_i];
  batch_.omega_j[n] = c.body_j < 0 ? Vec3::Zero() : b.angular_velocity[c.body_j];
  batch_.radius_i[n] = radius_i;
  batch_.radius_j[n] = radius_j;
  // I_r = 1 / (1/(1.4 m_i r_i^2) + 1/(1.4 m_j r_j^2)); a wall (radius_j = 0) leaves 1.4 m_i r_i^2.
  auto inverse_mass = [&](PetscInt body) { return (b.flags[body] & kFrozen) ? 0.0 : 1.0 / b.mass[body]; };
  batch_.rolling_inertia[n] =
      c.body_j < 0 ? 1.4 * b.mass[c.body_i] * radius_i * radius_i
                   : 1.4 * radius_i * radius_i * radius_j * radius_j /
                         (inverse_mass(c.body_i) * radius_j * radius_j + inverse_mass(c.body_j) * radius_i * radius_i);
  batch_.torque_i[n].setZero();
  batch_.torque_j[n].setZero();
}

std::size_t DemSystem::gather_pairs(std::size_t begin, std::size_t end, bool rolling) {
  const ContactColumns columns(particles_, neighbors_);
  NeighborList &nl = neighbors_;
  ContactGeometry c;
  std::size_t n = 0;
  for (std::size_t k = begin; k < end; ++k) {
    const PetscInt i = nl.first[k], j = nl.second[k];
    if (!columns.pair(k, i, j, &c)) {
      nl.pair_history.clear(k);
      continue;
    }
    batch_entry(n++, c, materials_.pair(columns.material[i], columns.material[j]), nl.pair_history.get(k),
                static_cast<PetscInt>(k), columns.radius[i], columns.radius[j], rolling);
  }
  return n;
}

std::size_t DemSystem::gather_walls(std::size_t begin, std::size_t end, bool rolling) {
  const ContactColumns columns(particles_, neighbors_);
  NeighborList &nl = neighbors_;
  ContactGeometry c;
  std::size_t n = 0;
  for (std::size_t k = begin; k < end; ++k) {
    const PetscInt i = nl.wall_sphere[k];
    const Wall &w = *walls_[nl.wall_index[k]];
    if (!columns.wall(w, i, &c)) {
      nl.wall_history.clear(k);
      continue;
    }
    batch_entry(n++, c, materials_.pair(columns.material[i], w.material()), nl.wall_history.get(k),
                static_cast<PetscInt>(k), columns.radius[i], 0.0, rolling);
  }
  return n;
}

void DemSystem::apply_contacts(std::size_t n, bool walls, bool rolling, PetscReal dt) {
  batch_.resize(n);
  contact_->compute(batch_, dt);
  cohesion_->compute(batch_);
  rolling_->compute(batch_, dt);
  const ContactColumns columns(particles_, neighbors_);
  NeighborList::HistoryColumns &kept = walls ? neighbors_.wall_history : neighbors_.pair_history;
  (walls ? stats_.wall_contacts : stats_.sphere_contacts) += static_cast<PetscInt>(n);
  for (std::size_t c = 0; c < n; ++c) {
    columns.apply(geometry_[c], batch_.force[c], batch_.normal_force[c],
                  rolling ? &batch_.torque_i[c] : nullptr, rolling ? &batch_.torque_j[c] : nullptr, &stats_);
    kept.set(candidate_[c], batch_.history[c]);
  }
}

PetscErrorCode DemSystem::compute_forces(PetscReal dt) {
  PetscFunctionBeginUser;
  PetscCall(refresh_neighbors());
  PetscCall(PetscLogEventBegin(contact_event_, 0, 0, 0, 0));
  // After kick_drift_place only the ghost rows still hold old forces.
  particles_.zero_forces(owned_forces_zeroed_ ? particles_.owned_bodies() : 0);
  owned_forces_zeroed_ = false;
  stats_ = ContactStats{};
  // Without rolling resistance no model reads the rolling inputs or writes torque_i/torque_j.
  const bool rolling = rolling_->adds_torque();
  if (!rolling && !cohesion_->adds_force()) {
    // The law is the only stage: no batch (contact_pass.hpp).
    ContactPass pass{ContactColumns(particles_, neighbors_), neighbors_, walls_, materials_, stats_};
    contact_->fused_pass(pass, dt);
  } else {
    // Room for a whole chunk; the batch keeps its storage between steps.
    batch_.resize(kContactChunk);
    geometry_.resize(kContactChunk);
    candidate_.resize(kContactChunk);
    const std::size_t npairs = neighbors_.first.size(), nwalls = neighbors_.wall_sphere.size();
    for (std::size_t k = 0; k < npairs; k += kContactChunk)
      apply_contacts(gather_pairs(k, std::min(npairs, k + kContactChunk), rolling), false, rolling, dt);
    for (std::size_t k = 0; k < nwalls; k += kContactChunk)
      apply_contacts(gather_walls(k, std::min(nwalls, k + kContactChunk), rolling), true, rolling, dt);
  }
  forces_ready_ = true;
  PetscCall(PetscLogFlops(120.0 * (stats_.sphere_contacts + stats_.wall_contacts)));
  PetscCall(PetscLogEventEnd(contact_event_, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscReal DemSystem::max_speed() const { return std::sqrt(body_sums().max_speed2); }

PetscReal DemSystem::max_wall_speed() const {
  PetscReal speed = 0.0;
  for (const auto &w : walls_) speed = std::max(speed, w->velocity().norm());
  return speed;
}

PetscErrorCode DemSystem::stable_step(StepLimitInfo *info) {
  bool rebuild;
  PetscFunctionBeginUser;
  PetscCall(step_limit(max_speed(), PETSC_MAX_REAL, info, &rebuild));
  PetscFunctionReturn(PETSC_SUCCESS);
}

const char *StepLimitInfo::reason() const {
  switch (binds) {
    case Bound::rayleigh_time: return "DEM Rayleigh time (raise -dem_dt_rayleigh_fraction to override)";
    case Bound::normal_dashpot:
      return "DEM normal dashpot (lower -dem_dt_dashpot_contacts to override)";
    case Bound::tangential_dashpot:
      return "DEM tangential dashpot (lower -dem_dt_dashpot_contacts to override)";
    default: return "DEM contact time (raise -dem_dt_contact_fraction to override)";
  }
}

// Three bounds for each pair of materials present, from the smallest radius and masses of each
// (conservative): a fraction of the contact time (accuracy of the impact), of the Rayleigh time
// (elastic waves, Hertzian laws) and the stable step of the explicit dashpots,
// dashpot_critical_step (include/talus/dem/dashpot_stability.hpp), normal and tangential, for
// -dem_dt_dashpot_contacts z contacts with the springs and dashpots of the impact the Hertz time
// assumes (ContactModel::linearised: the deepest overlap, the shortest stable step). Why
// z = 1.5 by default: the fastest contacts, impacts, are binary (z = 1), but a bed's body has
// several, and one contact's bound is not safe for them although they are far shallower than
// an impact's. The Couette bed at rest (segregation_rest_archimedes: e = 0.051, mu = 0.1, 700
// grains, Hertz-Mindlin) jitters from about the z = 1 bound on: at 0.07, 0.10, 0.15 and 0.20
// Hertz times (0.67, 0.95, 1.43 and 1.9 times the z = 1 bound, 0.105 t_H, set by the tangential
// dashpot) the drag of the liquid pumped through the bed was 0.00, 0.06, 2.4 and 5.2 % of its
// submerged weight, its fastest grains' rms speed 0.07, 0.12, 0.26 and 0.39 mm/s; with mu = 0.6
// a bed at 0.2 blew up. z = 1.5 allows 0.073 t_H there (0.69 of the z = 1 bound).
// A contact at the point rho = a + r n of a sphere (a: its centre from the body's, in the
// principal frame; n: the contact normal) moves under a unit force along t by
// 1/m + (rho x t)^T I^-1 (rho x t). Along n that is 1/m + (a x n)^T I^-1 (a x n)
// <= 1/m + lambda, lambda = max_|t|=1 (a x t)^T I^-1 (a x t), the largest eigenvalue of
// [a]x^T I^-1 [a]x; along a tangent, by the triangle inequality in the I^-1 norm,
// <= 1/m + (sqrt(lambda) + r / sqrt(I_min))^2. Times m these are scale-free (m a^2 / I and
// m r^2 / I do not depend on the diameter): 1 and 7/2 for a single sphere (a = 0), exact.
const DemSystem::ContactMobility &DemSystem::contact_mobility(std::int32_t t, std::int32_t local) {
  const auto &templates = particles_.templates();
  while (mobility_.size() < templates.size()) {
    const BodyTemplate &bt = templates[mobility_.size()];
    const Vec3 inverse = bt.unit_principal_moments.cwiseInverse() * bt.unit_volume;  // m I^-1
    std::vector<ContactMobility> spheres(bt.sphere_count());
    for (std::size_t k = 0; k < spheres.size(); ++k) {
      const Vec3 &a = bt.sphere_offsets[k];
      Eigen::Matrix3d cross;
      cross << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
      const Eigen::Matrix3d arm = cross.transpose() * inverse.asDiagonal() * cross;
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(arm, Eigen::EigenvaluesOnly);
      const PetscReal lambda = std::max(0.0, eigen.eigenvalues().maxCoeff());
      const PetscReal spin = std::sqrt(lambda) + bt.sphere_radii[k] * std::sqrt(inverse.maxCoeff());
      spheres[k] = {1.0 + lambda, 1.0 + spin * spin};
    }
    mobility_.push_back(std::move(spheres));
  }
  return mobility_[t][local];
}

PetscErrorCode DemSystem::step_limit(PetscReal vmax, PetscReal room, StepLimitInfo *info,
                                     bool *rebuild) {
  PetscFunctionBeginUser;
  *info = StepLimitInfo{};
  const Bodies &b = particles_.bodies();
  const Spheres &s = particles_.spheres();
  const int nm = materials_.size();
  // Per material present: smallest sphere radius, smallest body mass and contact masses,
  // recomputed only when bodies were added or removed; then one reduction with the speed.
  if (limit_layout_ != particles_.layout_version()) {
    std::vector<PetscReal> *columns[4] = {&limit_radius_, &limit_mass_, &limit_normal_mass_,
                                          &limit_tangential_mass_};
    for (auto *c : columns) c->assign(nm, PETSC_MAX_REAL);
    for (PetscInt i = 0; i < particles_.owned_spheres(); ++i) {
      const int m = s.material[i];
      const PetscInt body = s.body[i];
      PetscCheck(!materials_.material(m).rigid, comm_, PETSC_ERR_USER_INPUT,
                 "Body %lld is made of rigid material '%s' (-dem_material_%s_rigid): only walls "
                 "may be rigid",
                 (long long)b.id[body], materials_.material(m).name.c_str(),
                 materials_.material(m).name.c_str());
      const PetscReal mass = b.mass[body];
      const ContactMobility &f = contact_mobility(b.template_index[body], s.local[i]);
      limit_radius_[m] = std::min(limit_radius_[m], s.radius[i]);
      limit_mass_[m] = std::min(limit_mass_[m], mass);
      limit_normal_mass_[m] = std::min(limit_normal_mass_[m], mass / f.normal);
      limit_tangential_mass_[m] = std::min(limit_tangential_mass_[m], mass / f.tangential);
    }
    limit_layout_ = particles_.layout_version();
  }
  const PetscReal wall_speed = max_wall_speed();
  // MPI_MIN of (r, m, m_n, m_t, -v, room): one reduction per step, which also decides the rebuild.
  std::vector<PetscReal> &reduce = limit_reduce_;
  reduce.resize(4 * nm + 2);
  std::copy(limit_radius_.begin(), limit_radius_.end(), reduce.begin());
  std::copy(limit_mass_.begin(), limit_mass_.end(), reduce.begin() + nm);
  std::copy(limit_normal_mass_.begin(), limit_normal_mass_.end(), reduce.begin() + 2 * nm);
  std::copy(limit_tangential_mass_.begin(), limit_tangential_mass_.end(), reduce.begin() + 3 * nm);
  reduce[4 * nm] = -vmax;
  reduce[4 * nm + 1] = room;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, reduce.data(), 4 * nm + 2, MPIU_REAL, MPI_MIN, comm_));
  const PetscReal *rmin = reduce.data(), *mmin = reduce.data() + nm;
  const PetscReal *mn = reduce.data() + 2 * nm, *mt = reduce.data() + 3 * nm;
  vmax = -reduce[4 * nm];
  *rebuild = reduce[4 * nm + 1] < 0;
  min_radius_ = PETSC_MAX_REAL;
  for (int a = 0; a < nm; ++a) min_radius_ = std::min(min_radius_, rmin[a]);
  const PetscReal speed = std::max(reference_speed_, 2.0 * vmax + wall_speed);
  // The same inputs give the same limit: the driver's stable_step and the check in step() ask
  // of the same state, and the impact speed stays at its floor through slow stretches of a run
  // (the bounds' powers and roots, twice a step, were 0.3 % of the 10,000-sphere pour's time).
  std::vector<PetscReal> &inputs = limit_inputs_;
  inputs.assign(reduce.begin(), reduce.begin() + 4 * nm);
  inputs.push_back(speed);
  inputs.push_back(static_cast<PetscReal>(materials_.version()));
  for (const auto &w : walls_) inputs.push_back(w->material());
  if (inputs == limit_key_) {
    *info = limit_info_;
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  // Spheres of material a against spheres of material c, or against a wall of material c.
  auto consider = [&](int a, int c, bool wall) {
    auto pair_of = [](PetscReal x, PetscReal y) { return x * y / (x + y); };
    const PetscReal R = wall ? rmin[a] : pair_of(rmin[a], rmin[c]);
    const PetscReal m = wall ? mmin[a] : pair_of(mmin[a], mmin[c]);
    const PetscReal m_n = wall ? mn[a] : pair_of(mn[a], mn[c]);
    const PetscReal m_t = wall ? mt[a] : pair_of(mt[a], mt[c]);
    const PetscReal r_small = wall ? rmin[a] : std::min(rmin[a], rmin[c]);
    const PairProperties &pair = materials_.pair(a, c);
    const PetscReal tc = contact_->contact_time(pair, R, m, speed);
    const LinearisedContact lin = contact_->linearised(pair, R, m, speed);
    const PetscReal normal = dashpot_critical_step(lin.normal_stiffness, lin.normal_damping, m_n,
                                                   dashpot_contacts_);
    const PetscReal tangential = dashpot_critical_step(
        lin.tangential_stiffness, lin.tangential_damping, m_t, dashpot_contacts_);
    PetscReal tr = PETSC_MAX_REAL;
    if (contact_->rayleigh_limited()) {
      const Material &mat = materials_.material(a);
      tr = M_PI * r_small * std::sqrt(mat.density / mat.shear_modulus()) /
           (0.1631 * mat.poisson_ratio + 0.8766);
    }
    using Bound = StepLimitInfo::Bound;
    const std::pair<PetscReal, Bound> bounds[4] = {{contact_fraction_ * tc, Bound::contact_time},
                                                   {rayleigh_fraction_ * tr, Bound::rayleigh_time},
                                                   {normal, Bound::normal_dashpot},
                                                   {tangential, Bound::tangential_dashpot}};
    const auto &binding = *std::min_element(std::begin(bounds), std::end(bounds));
    if (binding.first < info->dt) {
      info->dt = binding.first;
      info->binds = binding.second;
      info->contact_time = tc;
      info->rayleigh_time = tr;
      info->dashpot_step = std::min(normal, tangential);
      info->pair = materials_.material(a).name + "-" + materials_.material(c).name;
      info->radius = r_small;
      info->speed = speed;
    }
  };
  for (int a = 0; a < nm; ++a) {
    if (rmin[a] == PETSC_MAX_REAL) continue;
    for (int c = a; c < nm; ++c) {
      if (rmin[c] == PETSC_MAX_REAL) continue;
      consider(a, c, false);
      if (c != a) consider(c, a, false);
    }
    for (const auto &w : walls_) consider(a, w->material(), true);
  }
  limit_key_.swap(inputs);
  limit_info_ = *info;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode DemSystem::step(PetscReal dt) {
  StepLimitInfo limit;
  bool rebuild = false;
  PetscFunctionBeginUser;
  if (!forces_ready_) {
    PetscCall(compute_forces(0.0));
    if (after_forces_) PetscCall(after_forces_());
  }
  // The coupling's half-kick: its translational kick plus the torque's. (Plain velocity Verlet
  // fuses its half-kicks with the drift and with the sums.) Migration may change which bodies
  // this rank owns between the two.
  auto coupled_half_kick = [&]() -> PetscErrorCode {
    PetscFunctionBeginUser;
    kick_rotation(particles_, 0.5 * dt);
    PetscCall(velocity_kick_(0.5 * dt));
    PetscFunctionReturn(PETSC_SUCCESS);
  };
  const PetscReal vmax = max_speed();  // the step limit uses the speeds the step starts with
  motion_valid_ = false;
  // Parallel runs: how far the drift may still go before some list is stale (walls' motion
  // included), reduced with the step limit. The margin is taken before the drift; the drift
  // bound reads the kicked velocities and angular momenta, which the drift leaves unchanged, so
  // it is taken after the drift, and so is the step limit: plain velocity Verlet then kicks and
  // drifts in one pass over the bodies (kick_drift). A step over the limit still stops the run.
  PetscReal room = after_drift_ ? neighbors_.margin(particles_, walls_) : PETSC_MAX_REAL;
  // One rank, plain velocity Verlet: the kick, the drift, the spheres' placement, the zeroing
  // of the consumed forces and the displacement scan of the staleness test in one sweep.
  const bool one_sweep = !velocity_kick_ && !after_drift_;
  PetscReal moved2 = 0.0;
  PetscCall(PetscLogEventBegin(integrate_event_, 0, 0, 0, 0));
  if (velocity_kick_) {
    PetscCall(coupled_half_kick());
    drift(particles_, dt);
  } else if (one_sweep) {
    // Ghost spheres (none without exchange hooks, but a store may hold some) keep the scan.
    const Vec3 *reference = particles_.total_spheres() == particles_.owned_spheres()
                                ? neighbors_.reference_positions(particles_)
                                : nullptr;
    moved2 = kick_drift_place(particles_, 0.5 * dt, gravity_, dt, reference);
    owned_forces_zeroed_ = true;
    if (!reference) moved2 = -1.0;  // stale() decides
  } else {
    kick_drift(particles_, 0.5 * dt, gravity_, dt);
  }
  PetscCall(PetscLogEventEnd(integrate_event_, 0, 0, 0, 0));
  if (after_drift_ && room > -PETSC_MAX_REAL) room -= drift_bound(particles_, dt) + max_wall_speed() * dt;
  PetscCall(step_limit(vmax, room, &limit, &rebuild));
  PetscCheck(dt <= limit.dt * (1.0 + 1e-12), comm_, PETSC_ERR_USER_INPUT,
             "The DEM time step %g s exceeds the safe limit %g s of the stiffest contact "
             "(%s, sphere radius %g m, impact speed %g m/s: contact time %g s, Rayleigh time "
             "%g s, stable step of the dashpots %g s; the limit is the %s); lower the time "
             "step, or accept the loss of accuracy by raising -dem_dt_contact_fraction (now %g) "
             "or -dem_dt_rayleigh_fraction (now %g), or the risk of instability by lowering "
             "-dem_dt_dashpot_contacts (now %g)",
             (double)dt, (double)limit.dt, limit.pair.c_str(), (double)limit.radius,
             (double)limit.speed, (double)limit.contact_time,
             limit.rayleigh_time == PETSC_MAX_REAL ? 0.0 : (double)limit.rayleigh_time,
             (double)limit.dashpot_step, limit.reason(), (double)contact_fraction_,
             (double)rayleigh_fraction_, (double)dashpot_contacts_);
  PetscCall(PetscLogEventBegin(integrate_event_, 0, 0, 0, 0));
  for (auto &w : walls_) w->advance(dt);
  if (!one_sweep) particles_.update_owned_spheres();
  PetscCall(PetscLogEventEnd(integrate_event_, 0, 0, 0, 0));
  // Re-sort when every list is rebuilt anyway (parallel: the global decision, so all ranks
  // migrate and build their halo from scratch; one rank: this list is stale). One scan for
  // staleness per step serves the sort, the parallel bound check and the contact pass.
  const bool sort_due = sort_interval_ > 0 && neighbors_.builds() >= next_sort_build_;
  if (after_drift_) {
    if (rebuild && before_reorder_) PetscCall(before_reorder_());
    if (sort_due && rebuild) PetscCall(sort_bodies());
    PetscCall(after_drift_(rebuild));
    // The decision said no sphere could pass skin/2; should one have, the bound is wrong.
    if (!rebuild) {
      list_known_fresh_ = !neighbors_.stale(particles_, walls_);
      PetscCheck(list_known_fresh_, PETSC_COMM_SELF, PETSC_ERR_PLIB,
                 "DEM neighbour list stale after a step that the rebuild bound (drift_bound) "
                 "declared safe; this is a bug in the parallel DEM, please report it with the "
                 "options file.");
    }
  } else {
    const bool stale = moved2 >= 0 && one_sweep ? neighbors_.stale_after(moved2, particles_, walls_)
                                                : neighbors_.stale(particles_, walls_);
    if (sort_due && stale) PetscCall(sort_bodies());
    list_known_fresh_ = !stale;
  }
  PetscCall(compute_forces(dt));
  if (after_forces_) PetscCall(after_forces_());
  PetscCall(PetscLogEventBegin(integrate_event_, 0, 0, 0, 0));
  if (velocity_kick_) {
    PetscCall(coupled_half_kick());
  } else {
    // Summed as the bodies are kicked, for the next step's limit and the time series.
    motion_ = kick_sums(particles_, 0.5 * dt, gravity_);
    motion_layout_ = particles_.layout_version();
    motion_valid_ = true;
  }
  PetscCall(PetscLogEventEnd(integrate_event_, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

DemSystem::BodySums DemSystem::body_sums() const {
  if (motion_valid_ && motion_layout_ == particles_.layout_version()) return motion_;
  return motion_sums(particles_.bodies(), particles_.owned_bodies());
}

}  // namespace talus::dem
