// The per-rank particle store (see include/talus/dem/particles.hpp): adding and removing owned
// bodies, deriving their spheres, and the ghost entries appended after them.
#include "talus/dem/particles.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace talus::dem {

PetscReal BodyTemplate::unit_bounding_radius() const {
  PetscReal r = 0.0;
  for (std::size_t i = 0; i < sphere_radii.size(); ++i)
    r = std::max(r, sphere_offsets[i].norm() + sphere_radii[i]);
  return r;
}

BodyTemplate BodyTemplate::sphere() {
  BodyTemplate t;
  t.name = "sphere";
  t.sphere_offsets = {Vec3::Zero()};
  t.sphere_radii = {0.5};
  t.unit_volume = M_PI / 6.0;
  t.unit_principal_moments = Vec3::Constant(M_PI / 60.0);
  return t;
}

ParticleStore::ParticleStore() { templates_.push_back(BodyTemplate::sphere()); }

std::int32_t ParticleStore::add_template(BodyTemplate t) {
  templates_.push_back(std::move(t));
  return static_cast<std::int32_t>(templates_.size() - 1);
}

// Called for every owned body at every re-ordering (each neighbour-list build of a sorted
// run): kept cheap for single spheres.
void ParticleStore::append_spheres_of(PetscInt b) {
  const BodyTemplate &t = templates_[bodies_.template_index[b]];
  const PetscReal d = bodies_.diameter[b];
  bodies_.first_sphere[b] = static_cast<PetscInt>(spheres_.size());
  bodies_.sphere_count[b] = static_cast<std::int32_t>(t.sphere_count());
  // Only grown (re-orderings rewrite them in place; entries past the owned bodies are unused).
  if (inverse_mass_.size() <= static_cast<std::size_t>(b)) {
    inverse_mass_.resize(b + 1);
    inverse_moment_.resize(b + 1);
  }
  inverse_mass_[b] = 1.0 / bodies_.mass[b];
  inverse_moment_[b] = (bodies_.flags[b] & kIsotropic) ? 1.0 / bodies_.principal_moments[b].x() : 0.0;
  // A sphere at the centre needs no rotation matrix (R 0 = 0).
  const bool centred = t.sphere_count() == 1 && t.sphere_offsets[0].isZero(0.0);
  const Eigen::Matrix3d R = centred ? Eigen::Matrix3d() : bodies_.orientation[b].toRotationMatrix();
  for (std::size_t k = 0; k < t.sphere_count(); ++k) {
    spheres_.body.push_back(b);
    spheres_.local.push_back(static_cast<std::int32_t>(k));
    if (centred)
      spheres_.position.push_back(bodies_.position[b]);
    else
      spheres_.position.push_back(bodies_.position[b] + d * (R * t.sphere_offsets[k]));
    spheres_.radius.push_back(d * t.sphere_radii[k]);
    spheres_.material.push_back(bodies_.material[b]);
  }
}

PetscErrorCode ParticleStore::add_body(const NewBody &nb, PetscInt *index) {
  PetscFunctionBeginUser;
  PetscCheck(total_bodies() == owned_bodies_ && total_spheres() == owned_spheres_, PETSC_COMM_SELF,
             PETSC_ERR_ORDER, "Clear the ghost particles before adding owned bodies");
  PetscCheck(nb.template_index >= 0 && nb.template_index < (std::int32_t)templates_.size(),
             PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "Body %lld uses template %d but only %zu templates are defined", (long long)nb.id,
             (int)nb.template_index, templates_.size());
  PetscCheck(nb.diameter > 0 && nb.density > 0, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "Body %lld needs a positive diameter and density (got %g m, %g kg/m^3)",
             (long long)nb.id, (double)nb.diameter, (double)nb.density);
  const BodyTemplate &t = templates_[nb.template_index];
  const PetscReal d = nb.diameter;
  const PetscInt b = total_bodies();
  bodies_.for_each_field([](auto &column) { column.emplace_back(); });
  bodies_.id[b] = nb.id;
  bodies_.template_index[b] = nb.template_index;
  bodies_.size_class[b] = nb.size_class;
  bodies_.material[b] = nb.material;
  bodies_.diameter[b] = d;
  bodies_.mass[b] = nb.density * t.unit_volume * d * d * d;
  const Vec3 I = nb.density * std::pow(d, 5) * t.unit_principal_moments;
  bodies_.principal_moments[b] = I;
  const bool isotropic = I.x() == I.y() && I.y() == I.z();
  bodies_.flags[b] = isotropic ? std::uint8_t(nb.flags | kIsotropic) : std::uint8_t(nb.flags & ~kIsotropic);
  bodies_.position[b] = nb.position;
  bodies_.velocity[b] = nb.velocity;
  bodies_.orientation[b] = nb.orientation.normalized();
  bodies_.angular_velocity[b] = nb.angular_velocity;
  // L = R I R^T omega (world frame).
  const Eigen::Matrix3d R = bodies_.orientation[b].toRotationMatrix();
  bodies_.angular_momentum[b] =
      R * bodies_.principal_moments[b].cwiseProduct(R.transpose() * nb.angular_velocity);
  bodies_.force[b].setZero();
  bodies_.torque[b].setZero();
  append_spheres_of(b);
  owned_bodies_ = total_bodies();
  owned_spheres_ = total_spheres();
  ++layout_version_;
  if (index) *index = b;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode ParticleStore::remove_bodies(std::span<const PetscInt> indices) {
  PetscFunctionBeginUser;
  PetscCheck(total_bodies() == owned_bodies_ && total_spheres() == owned_spheres_, PETSC_COMM_SELF,
             PETSC_ERR_ORDER, "Clear the ghost particles before removing owned bodies");
  if (indices.empty()) PetscFunctionReturn(PETSC_SUCCESS);  // most migrations remove none
  std::vector<char> remove(owned_bodies_, 0);
  for (PetscInt i : indices) {
    PetscCheck(i >= 0 && i < owned_bodies_ && !remove[i], PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
               "Cannot remove body index %" PetscInt_FMT " (owned bodies: %" PetscInt_FMT
               ", or listed twice)",
               i, owned_bodies_);
    remove[i] = 1;
  }
  PetscInt kept = 0;
  for (PetscInt b = 0; b < owned_bodies_; ++b) {
    if (remove[b]) continue;
    if (kept != b) bodies_.for_each_field([&](auto &column) { column[kept] = column[b]; });
    ++kept;
  }
  bodies_.for_each_field([&](auto &column) { column.resize(kept); });
  owned_bodies_ = kept;
  rebuild_owned_spheres();
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode ParticleStore::reorder_bodies(std::span<const PetscInt> order) {
  PetscFunctionBeginUser;
  PetscCheck(total_bodies() == owned_bodies_ && total_spheres() == owned_spheres_, PETSC_COMM_SELF,
             PETSC_ERR_ORDER, "Clear the ghost particles before reordering owned bodies");
  PetscCheck(static_cast<PetscInt>(order.size()) == owned_bodies_, PETSC_COMM_SELF,
             PETSC_ERR_ARG_SIZ, "A body order of %zu entries for %" PetscInt_FMT " bodies",
             order.size(), owned_bodies_);
  bodies_.for_each_field([&](auto &column) {
    // Gathered into fresh storage: no copy of the column first.
    std::remove_reference_t<decltype(column)> permuted;
    permuted.reserve(column.size());
    for (const PetscInt k : order) permuted.push_back(column[k]);
    column.swap(permuted);
  });
  rebuild_owned_spheres();
  PetscFunctionReturn(PETSC_SUCCESS);
}

void ParticleStore::rebuild_owned_spheres() {
  spheres_.for_each_field([](auto &column) { column.clear(); });
  for (PetscInt b = 0; b < owned_bodies_; ++b) append_spheres_of(b);
  owned_spheres_ = total_spheres();
  ++layout_version_;
}

void ParticleStore::update_owned_spheres() {
  // Raw columns for the fast path: through the vectors, each (SSE, may-alias) store would
  // reload the columns' data pointers.
  const PetscInt *first_sphere = bodies_.first_sphere.data();
  const std::int32_t *count = bodies_.sphere_count.data();
  const Vec3 *body_position = bodies_.position.data();
  Vec3 *sphere_position = spheres_.position.data();
  for (PetscInt b = 0; b < owned_bodies_; ++b) {
    const PetscInt first = first_sphere[b];
    if (count[b] == 1) {  // fast path: the sphere sits at the centre of mass
      sphere_position[first] = body_position[b];
      continue;
    }
    update_spheres_of(b);
  }
}

void ParticleStore::update_spheres_of(PetscInt b) {
  const BodyTemplate &t = templates_[bodies_.template_index[b]];
  const Eigen::Matrix3d R = bodies_.orientation[b].toRotationMatrix();
  const PetscReal d = bodies_.diameter[b];
  const PetscInt first = bodies_.first_sphere[b];
  for (std::int32_t k = 0; k < bodies_.sphere_count[b]; ++k)
    spheres_.position[first + k] = bodies_.position[b] + d * (R * t.sphere_offsets[k]);
}

void ParticleStore::clear_ghosts() {
  bodies_.for_each_field([&](auto &column) { column.resize(owned_bodies_); });
  spheres_.for_each_field([&](auto &column) { column.resize(owned_spheres_); });
  ++layout_version_;
}

PetscInt ParticleStore::append_ghost_body() {
  bodies_.for_each_field([](auto &column) { column.emplace_back(); });
  ++layout_version_;
  const PetscInt b = total_bodies() - 1;
  bodies_.orientation[b] = Quat::Identity();
  for (auto *v : {&bodies_.principal_moments[b], &bodies_.position[b], &bodies_.velocity[b],
                  &bodies_.angular_momentum[b], &bodies_.angular_velocity[b], &bodies_.force[b],
                  &bodies_.torque[b]})
    v->setZero();
  bodies_.id[b] = -1;
  bodies_.template_index[b] = bodies_.size_class[b] = bodies_.material[b] = 0;
  bodies_.flags[b] = 0;
  bodies_.diameter[b] = bodies_.mass[b] = 0.0;
  bodies_.first_sphere[b] = -1;
  bodies_.sphere_count[b] = 0;
  return b;
}

PetscInt ParticleStore::append_ghost_sphere(PetscInt body, std::int32_t local, const Vec3 &position,
                                            PetscReal radius, std::int32_t material) {
  spheres_.body.push_back(body);
  spheres_.local.push_back(local);
  spheres_.position.push_back(position);
  spheres_.radius.push_back(radius);
  spheres_.material.push_back(material);
  ++layout_version_;
  return total_spheres() - 1;
}

PetscReal ParticleStore::max_sphere_radius() const {
  PetscReal r = 0.0;
  for (PetscInt s = 0; s < owned_spheres_; ++s) r = std::max(r, spheres_.radius[s]);
  return r;
}

PetscReal ParticleStore::max_bounding_radius() const {
  PetscReal r = 0.0;
  for (PetscInt b = 0; b < owned_bodies_; ++b)
    r = std::max(r, bodies_.diameter[b] * templates_[bodies_.template_index[b]].unit_bounding_radius());
  return r;
}

void ParticleStore::zero_forces(PetscInt from) {
  for (std::size_t b = from; b < bodies_.size(); ++b) bodies_.force[b].setZero(), bodies_.torque[b].setZero();
}

}  // namespace talus::dem
