// The packets of the fused contact pass, chosen once from the CPU (include/talus/dem/lanes.hpp).
#include "talus/dem/lanes.hpp"

namespace talus::dem::lanes {

Packets &packets() {
  static Packets chosen = [] {
#if defined(__x86_64__)
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx2")) return Packets::kAvx2;
#endif
    return Packets::kSse2;
  }();
  return chosen;
}

}  // namespace talus::dem::lanes
