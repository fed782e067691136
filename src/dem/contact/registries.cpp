// Fills the contact, rolling and cohesion model registries from their .def lists, and holds
// what every contact law shares: the batch container (see include/talus/dem/contact_model.hpp).
#include <cmath>

#include "talus/dem/contact_model.hpp"

namespace talus::dem {

#define TALUS_CONTACT_MODEL(name, description) std::unique_ptr<ContactModel> make_##name();
#include "contact_models.def"
#undef TALUS_CONTACT_MODEL
#define TALUS_ROLLING_MODEL(name, description) std::unique_ptr<RollingModel> make_rolling_##name();
#include "rolling_models.def"
#undef TALUS_ROLLING_MODEL
#define TALUS_COHESION_MODEL(name, description) \
  std::unique_ptr<CohesionModel> make_cohesion_##name();
#include "cohesion_models.def"
#undef TALUS_COHESION_MODEL

const ContactModelRegistry &contact_models() {
  static const ContactModelRegistry registry = [] {
    ContactModelRegistry r("contact model (-dem_contact_model)");
#define TALUS_CONTACT_MODEL(name, description) r.add(#name, description, make_##name);
#include "contact_models.def"
#undef TALUS_CONTACT_MODEL
    return r;
  }();
  return registry;
}

const RollingModelRegistry &rolling_models() {
  static const RollingModelRegistry registry = [] {
    RollingModelRegistry r("rolling resistance model (-dem_rolling_model)");
#define TALUS_ROLLING_MODEL(name, description) r.add(#name, description, make_rolling_##name);
#include "rolling_models.def"
#undef TALUS_ROLLING_MODEL
    return r;
  }();
  return registry;
}

const CohesionModelRegistry &cohesion_models() {
  static const CohesionModelRegistry registry = [] {
    CohesionModelRegistry r("cohesion model (-dem_cohesion_model)");
#define TALUS_COHESION_MODEL(name, description) r.add(#name, description, make_cohesion_##name);
#include "cohesion_models.def"
#undef TALUS_COHESION_MODEL
    return r;
  }();
  return registry;
}

void ContactBatch::resize(std::size_t n) {
  count_ = n;
  if (n <= overlap.size()) return;
  for (auto *v : {&normal, &velocity, &omega_i, &omega_j, &force, &torque_i, &torque_j})
    v->resize(n);
  for (auto *v : {&overlap, &radius_i, &radius_j, &effective_radius, &effective_mass,
                  &rolling_inertia, &normal_force, &normal_stiffness})
    v->resize(n);
  pair.resize(n);
  history.resize(n);
}

}  // namespace talus::dem
