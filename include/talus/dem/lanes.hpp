// Number types of the contact laws: a double (one contact), or a packet of doubles holding one
// contact per SIMD lane. The laws (contact_model.hpp, src/dem/contact/) are written once as
// templates on the number type, so the scalar batch and the packets of the fused pass
// (contact_pass.hpp) run the same operations in the same order: IEEE add, mul, div and sqrt are
// correctly rounded in vector and scalar form alike, and so the lanes' results are bit for bit
// the scalar ones. Branches become selects, which compute both sides; a side that would divide
// by zero in the lanes that do not take it divides by one instead (no 0/0 there: PETSc's
// -fp_trap would stop the run).
//
// Packets are GCC's vector extensions (Clang has them too), not std::experimental::simd or
// intrinsics: their width is a type, not the compiler's -m flags, so a function compiled for
// AVX2 by target("avx2") (contact_pass.hpp) turns 4-wide packets into ymm instructions, while
// the baseline x86-64 binary's default code uses 2-wide SSE2 ones; std::experimental::simd
// picks its implementation by the macros of the whole translation unit (__AVX__), and
// _mm256 intrinsics cannot be inlined into code compiled for the baseline. Square roots and
// cube roots are written per lane: with -fno-math-errno GCC makes the lanes' sqrt one sqrtpd
// (there is no vector cbrt; the linear law's runs per lane).
#pragma once
#include <cmath>
#include <cstring>
#include <initializer_list>
#include <type_traits>

namespace talus::dem::lanes {

typedef double Packet2 __attribute__((vector_size(16)));
typedef double Packet4 __attribute__((vector_size(32)));

// The packets of the fused pass: 4-wide where the CPU has AVX2, else 2-wide (SSE2, which every
// x86-64 has). Tests set it to check both.
enum class Packets { kSse2, kAvx2 };
Packets &packets();
// Runs f(width) with 2-wide packets and then with the CPU's own (4-wide where it has AVX2), and
// gives the CPU's choice back however f leaves (a test's failed ASSERT).
template <class F>
void for_each_packet_width(F f) {
  struct Restore {
    Packets native = packets();
    ~Restore() { packets() = native; }
  } restore;
  for (const Packets p : {Packets::kSse2, restore.native}) {
    packets() = p;
    f(p == Packets::kAvx2 ? 4 : 2);
  }
}

// The 4-wide packet is passed in a ymm register only in AVX code; the functions that take or
// return one are always inlined into it, so the ABI -Wpsabi warns about (in the laws too,
// which turn the warning off) is never used.
#define TALUS_LANES_BEGIN \
  _Pragma("GCC diagnostic push") _Pragma("GCC diagnostic ignored \"-Wpsabi\"")
#define TALUS_LANES_END _Pragma("GCC diagnostic pop")
TALUS_LANES_BEGIN

template <class T>
constexpr int kWidth = sizeof(T) / sizeof(double);

template <class T>
[[gnu::always_inline]] inline T broadcast(double x) {
  if constexpr (std::is_same_v<T, double>) {
    return x;
  } else {
    T r;
    for (int l = 0; l < kWidth<T>; ++l) r[l] = x;
    return r;
  }
}
// Lanes [0, kWidth<T>) of packet T from p[0 .. kWidth<T>), and back.
template <class T>
[[gnu::always_inline]] inline T load(const double *p) {
  T r;
  std::memcpy(&r, p, sizeof r);
  return r;
}
template <class T>
[[gnu::always_inline]] inline void store(const T &x, double *p) {
  std::memcpy(p, &x, sizeof x);
}

template <class T, class F>
[[gnu::always_inline]] inline T per_lane(T x, F f) {
  if constexpr (std::is_same_v<T, double>) {
    return f(x);
  } else {
    for (int l = 0; l < kWidth<T>; ++l) x[l] = f(x[l]);
    return x;
  }
}
template <class T>
[[gnu::always_inline]] inline T sqrt(T x) {
  return per_lane(x, [](double v) { return std::sqrt(v); });
}
template <class T>
[[gnu::always_inline]] inline T cbrt(T x) {
  return per_lane(x, [](double v) { return std::cbrt(v); });
}

// `mask ? a : b` per lane: mask is a bool for a double, a comparison's lane mask for a packet.
template <class M, class T>
[[gnu::always_inline]] inline T select(const M &mask, const T &a, const T &b) {
  return mask ? a : b;
}

// A 3-vector of number type T, with the operations of Eigen's Vector3d in Eigen's order
// (dot: (x x' + y y') + z z'), so that Vector3<double> gives Eigen's bits.
template <class T>
struct Vector3 {
  T x, y, z;

  [[gnu::always_inline]] Vector3 operator+(const Vector3 &o) const {
    return {x + o.x, y + o.y, z + o.z};
  }
  [[gnu::always_inline]] Vector3 operator-(const Vector3 &o) const {
    return {x - o.x, y - o.y, z - o.z};
  }
  [[gnu::always_inline]] Vector3 &operator+=(const Vector3 &o) { return *this = *this + o; }
  // s: a T or a double (broadcast to every lane)
  template <class S>
  [[gnu::always_inline]] Vector3 operator*(const S &s) const {
    return {x * s, y * s, z * s};
  }
  [[gnu::always_inline]] T dot(const Vector3 &o) const { return x * o.x + y * o.y + z * o.z; }
  [[gnu::always_inline]] T squared_norm() const { return dot(*this); }
};
template <class T>
[[gnu::always_inline]] inline Vector3<T> operator*(const T &s, const Vector3<T> &v) {
  return {s * v.x, s * v.y, s * v.z};
}
template <class M, class T>
[[gnu::always_inline]] inline Vector3<T> select(const M &mask, const Vector3<T> &a,
                                                const Vector3<T> &b) {
  return {select(mask, a.x, b.x), select(mask, a.y, b.y), select(mask, a.z, b.z)};
}

TALUS_LANES_END

}  // namespace talus::dem::lanes
