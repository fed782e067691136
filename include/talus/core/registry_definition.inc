// Defines a model family's registry accessor from its checked-in list (one line per model), so
// every family fills its talus::Registry the same way. Include it inside the family's namespace
// after defining:
//   TALUS_REGISTRY_LIST       the list file by its path from src/, e.g. "scene/scene_list.def"
//   TALUS_REGISTRY_INTERFACE  the models' base class (the factories return unique_ptr of it)
//   TALUS_REGISTRY_TYPE       the Registry<...> type
//   TALUS_REGISTRY_ACCESSOR   the accessor function it defines, e.g. scenes
//   TALUS_REGISTRY_FAMILY     the family's name in -help and error messages, e.g. "scene"
//   TALUS_REGISTRY_FACTORY    the factories' name prefix: model `x` is built by <prefix>x()
// and the list's entry macro as TALUS_MODEL (e.g. `#define TALUS_SCENE TALUS_MODEL`), whose
// lines read ENTRY(name, "description"). Everything defined here and above is undefined at the
// end, so one file may define several families.
#define TALUS_REGISTRY_PASTE_(a, b) a##b
#define TALUS_REGISTRY_PASTE(a, b) TALUS_REGISTRY_PASTE_(a, b)

#define TALUS_MODEL(name, description) \
  std::unique_ptr<TALUS_REGISTRY_INTERFACE> TALUS_REGISTRY_PASTE(TALUS_REGISTRY_FACTORY, name)();
#include TALUS_REGISTRY_LIST
#undef TALUS_MODEL

const TALUS_REGISTRY_TYPE &TALUS_REGISTRY_ACCESSOR() {
  static const TALUS_REGISTRY_TYPE registry = [] {
    TALUS_REGISTRY_TYPE r(TALUS_REGISTRY_FAMILY);
#define TALUS_MODEL(name, description) \
  r.add(#name, description, TALUS_REGISTRY_PASTE(TALUS_REGISTRY_FACTORY, name));
#include TALUS_REGISTRY_LIST
#undef TALUS_MODEL
    return r;
  }();
  return registry;
}

#undef TALUS_REGISTRY_PASTE
#undef TALUS_REGISTRY_PASTE_
#undef TALUS_REGISTRY_LIST
#undef TALUS_REGISTRY_INTERFACE
#undef TALUS_REGISTRY_TYPE
#undef TALUS_REGISTRY_ACCESSOR
#undef TALUS_REGISTRY_FAMILY
#undef TALUS_REGISTRY_FACTORY
