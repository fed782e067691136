// Fills the turbulence-model registry from model_list.def.
#include "talus/turbulence/model.hpp"

namespace talus::turbulence {

#define TALUS_TURBULENCE TALUS_MODEL
#define TALUS_REGISTRY_LIST "turbulence/model_list.def"
#define TALUS_REGISTRY_INTERFACE Model
#define TALUS_REGISTRY_TYPE ModelRegistry
#define TALUS_REGISTRY_ACCESSOR models
#define TALUS_REGISTRY_FAMILY "turbulence model"
#define TALUS_REGISTRY_FACTORY make_
#include "talus/core/registry_definition.inc"
#undef TALUS_TURBULENCE

}  // namespace talus::turbulence
