// Fills the contact, rolling and cohesion model registries from their .def lists, and holds
// what every contact law shares: the batch container (see include/talus/dem/contact_model.hpp).
#include <cmath>

#include "talus/dem/contact_model.hpp"

namespace talus::dem {

#define TALUS_CONTACT_MODEL TALUS_MODEL
#define TALUS_REGISTRY_LIST "dem/contact/contact_models.def"
#define TALUS_REGISTRY_INTERFACE ContactModel
#define TALUS_REGISTRY_TYPE ContactModelRegistry
#define TALUS_REGISTRY_ACCESSOR contact_models
#define TALUS_REGISTRY_FAMILY "contact model (-dem_contact_model)"
#define TALUS_REGISTRY_FACTORY make_
#include "talus/core/registry_definition.inc"
#undef TALUS_CONTACT_MODEL

#define TALUS_ROLLING_MODEL TALUS_MODEL
#define TALUS_REGISTRY_LIST "dem/contact/rolling_models.def"
#define TALUS_REGISTRY_INTERFACE RollingModel
#define TALUS_REGISTRY_TYPE RollingModelRegistry
#define TALUS_REGISTRY_ACCESSOR rolling_models
#define TALUS_REGISTRY_FAMILY "rolling resistance model (-dem_rolling_model)"
#define TALUS_REGISTRY_FACTORY make_rolling_
#include "talus/core/registry_definition.inc"
#undef TALUS_ROLLING_MODEL

#define TALUS_COHESION_MODEL TALUS_MODEL
#define TALUS_REGISTRY_LIST "dem/contact/cohesion_models.def"
#define TALUS_REGISTRY_INTERFACE CohesionModel
#define TALUS_REGISTRY_TYPE CohesionModelRegistry
#define TALUS_REGISTRY_ACCESSOR cohesion_models
#define TALUS_REGISTRY_FAMILY "cohesion model (-dem_cohesion_model)"
#define TALUS_REGISTRY_FACTORY make_cohesion_
#include "talus/core/registry_definition.inc"
#undef TALUS_COHESION_MODEL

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
