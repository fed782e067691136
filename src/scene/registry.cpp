// Fills the scene registry from scene_list.def.
#include "talus/scene/scene.hpp"

namespace talus::scene {

#define TALUS_SCENE TALUS_MODEL
#define TALUS_REGISTRY_LIST "scene/scene_list.def"
#define TALUS_REGISTRY_INTERFACE Scene
#define TALUS_REGISTRY_TYPE SceneRegistry
#define TALUS_REGISTRY_ACCESSOR scenes
#define TALUS_REGISTRY_FAMILY "scene"
#define TALUS_REGISTRY_FACTORY make_
#include "talus/core/registry_definition.inc"
#undef TALUS_SCENE

}  // namespace talus::scene
