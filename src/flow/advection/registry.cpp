// Fills the advection-scheme registry from advection_list.def.
#include "talus/flow/advection.hpp"

namespace talus::flow {

#define TALUS_ADVECTION TALUS_MODEL
#define TALUS_REGISTRY_LIST "flow/advection/advection_list.def"
#define TALUS_REGISTRY_INTERFACE AdvectionScheme
#define TALUS_REGISTRY_TYPE AdvectionRegistry
#define TALUS_REGISTRY_ACCESSOR advection_schemes
#define TALUS_REGISTRY_FAMILY "advection scheme"
#define TALUS_REGISTRY_FACTORY make_
#include "talus/core/registry_definition.inc"
#undef TALUS_ADVECTION

}  // namespace talus::flow
