// Velocity Verlet and the splitting free-rotor drift (see include/talus/dem/integrator.hpp).
#include "talus/dem/integrator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "talus/dem/lanes.hpp"

// The sweeps run on packets (lanes.hpp), always inlined; GCC reports their ABI at the end of
// the file, past any pop.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace talus::dem {

namespace {

inline bool isotropic(const Vec3 &I) { return I.x() == I.y() && I.y() == I.z(); }

// The free single spheres of a pour are swept four at a time (kick_drift_place, kick_sums) in
// the packets of lanes.hpp: D4 holds one value of four bodies, or four of the twelve components
// of four consecutive rows of a Vec3 column. The sweeps run compiled for AVX2 or for the
// baseline (SSE2 pairs), as lanes::packets() says; neither has FMA, and every lane does the
// scalar code's operations in its order, so both are bit for bit the scalar path.
using D4 = lanes::Packet4;
using I4 = std::int64_t __attribute__((vector_size(32)));  // lane masks and shuffles
template <class T>
struct QuatOf {
  T x, y, z, w;
};

// Four doubles anywhere in a column (aligned to a double only).
using D4Unaligned = double __attribute__((vector_size(32), aligned(8), may_alias));
[[gnu::always_inline]] inline D4 load4(const PetscReal *p) { return *reinterpret_cast<const D4Unaligned *>(p); }
[[gnu::always_inline]] inline void store4(PetscReal *p, const D4 &d) { *reinterpret_cast<D4Unaligned *>(p) = d; }
// Rows i..i+3 of a Vec3 column: twelve components in three D4, x0 y0 z0 x1 | y1 z1 x2 y2 | z2 x3 y3 z3,
// with the elementwise arithmetic of Eigen's vectors (written out: GCC keeps loops over the
// three in memory).
struct Rows {
  D4 r0, r1, r2;
  [[gnu::always_inline]] static Rows load(const Vec3 *v) {
    const PetscReal *p = v->data();
    return {load4(p), load4(p + 4), load4(p + 8)};
  }
  [[gnu::always_inline]] void store(Vec3 *v) const {
    PetscReal *p = v->data();
    store4(p, r0), store4(p + 4, r1), store4(p + 8, r2);
  }
};
[[gnu::always_inline]] inline Rows operator+(const Rows &a, const Rows &b) { return {a.r0 + b.r0, a.r1 + b.r1, a.r2 + b.r2}; }
[[gnu::always_inline]] inline Rows operator-(const Rows &a, const Rows &b) { return {a.r0 - b.r0, a.r1 - b.r1, a.r2 - b.r2}; }
[[gnu::always_inline]] inline Rows operator*(const Rows &a, const Rows &b) { return {a.r0 * b.r0, a.r1 * b.r1, a.r2 * b.r2}; }
[[gnu::always_inline]] inline Rows operator/(const Rows &a, const Rows &b) { return {a.r0 / b.r0, a.r1 / b.r1, a.r2 / b.r2}; }
[[gnu::always_inline]] inline Rows operator*(PetscReal a, const Rows &b) { return {a * b.r0, a * b.r1, a * b.r2}; }
// A value per body spread over its components in Rows.
[[gnu::always_inline]] inline Rows spread(const D4 &d) {
  return {__builtin_shuffle(d, I4{0, 0, 0, 1}), __builtin_shuffle(d, I4{1, 1, 2, 2}),
          __builtin_shuffle(d, I4{2, 3, 3, 3})};
}
// The components of Rows one body a lane.
[[gnu::always_inline]] inline lanes::Vector3<D4> per_body(const Rows &v) {
  const D4 &a = v.r0, &b = v.r1, &c = v.r2;
  return {__builtin_shuffle(__builtin_shuffle(a, b, I4{0, 3, 6, 5}), c, I4{0, 1, 2, 5}),
          __builtin_shuffle(__builtin_shuffle(a, b, I4{1, 4, 7, 7}), c, I4{0, 1, 2, 6}),
          __builtin_shuffle(__builtin_shuffle(a, b, I4{2, 5, 2, 5}), c, I4{0, 1, 4, 7})};
}
// Quaternions i..i+3 (coefficients x y z w each) one body a lane, and back: the same transpose.
[[gnu::always_inline]] inline QuatOf<D4> transpose(const D4 &q0, const D4 &q1, const D4 &q2, const D4 &q3) {
  const D4 t0 = __builtin_shuffle(q0, q1, I4{0, 4, 2, 6}), t1 = __builtin_shuffle(q0, q1, I4{1, 5, 3, 7});
  const D4 t2 = __builtin_shuffle(q2, q3, I4{0, 4, 2, 6}), t3 = __builtin_shuffle(q2, q3, I4{1, 5, 3, 7});
  return {__builtin_shuffle(t0, t2, I4{0, 1, 4, 5}), __builtin_shuffle(t1, t3, I4{0, 1, 4, 5}),
          __builtin_shuffle(t0, t2, I4{2, 3, 6, 7}), __builtin_shuffle(t1, t3, I4{2, 3, 6, 7})};
}
[[gnu::always_inline]] inline QuatOf<D4> load_quats(const Quat *q) {
  return transpose(load4(q[0].coeffs().data()), load4(q[1].coeffs().data()), load4(q[2].coeffs().data()),
                   load4(q[3].coeffs().data()));
}
[[gnu::always_inline]] inline void store_quats(Quat *q, const QuatOf<D4> &r) {
  const QuatOf<D4> c = transpose(r.x, r.y, r.z, r.w);
  store4(q[0].coeffs().data(), c.x), store4(q[1].coeffs().data(), c.y);
  store4(q[2].coeffs().data(), c.z), store4(q[3].coeffs().data(), c.w);
}
[[gnu::always_inline]] inline bool all(const I4 &m) { return (m[0] & m[1] & m[2] & m[3]) != 0; }
[[gnu::always_inline]] inline D4 max_lanes(const D4 &a, const D4 &b) { return a < b ? b : a; }  // std::max's

// Eigen's orders of the sums, so that lanes round as Eigen's scalar code does (lanes::Vector3
// for 3-vectors): |q|^2 as (x^2 + z^2) + (y^2 + w^2) and the product of two quaternions as its
// SSE2 code (Eigen/src/Geometry/arch/Geometry_SIMD.h) forms it.
template <class T>
[[gnu::always_inline]] inline T squared_norm(const QuatOf<T> &q) {
  return (q.x * q.x + q.z * q.z) + (q.y * q.y + q.w * q.w);
}
template <class T>
[[gnu::always_inline]] inline QuatOf<T> product(const QuatOf<T> &a, const QuatOf<T> &b) {
  return {(a.w * b.x + a.y * b.z) - (a.z * b.y - a.x * b.w), (a.w * b.y + a.y * b.w) + (a.z * b.x - a.x * b.z),
          (a.w * b.z - a.y * b.x) + (a.z * b.w + a.x * b.y), (a.w * b.w - a.y * b.y) - (a.z * b.z + a.x * b.x)};
}

// The rotation by the vector `angle` (about angle/|angle| by |angle|) as a quaternion. A DEM
// step turns a sphere by a small angle, where the series of cos and sin(x)/x of the half
// angle x are exact to rounding (the first omitted terms are below 1e-20 for x < 0.01), so
// the common case needs no sincos: small_rotation, for x2 < 1e-4.
template <class T>
[[gnu::always_inline]] inline QuatOf<T> small_rotation(const lanes::Vector3<T> &angle, const T &x2) {
  // Products with the reciprocals: a division by a constant stays a (slow) division.
  const T c = 1.0 - x2 * 0.5 * (1.0 - x2 * (1.0 / 12) * (1.0 - x2 * (1.0 / 30) * (1.0 - x2 * (1.0 / 56))));
  const T sinc = 1.0 - x2 * (1.0 / 6) * (1.0 - x2 * (1.0 / 20) * (1.0 - x2 * (1.0 / 42)));
  const T half = 0.5 * sinc;
  return {half * angle.x, half * angle.y, half * angle.z, c};
}
[[gnu::always_inline]] inline Quat rotation_by(const Vec3 &angle) {
  const PetscReal x2 = 0.25 * angle.squaredNorm();
  if (x2 >= 1e-4) {
    const PetscReal a = std::sqrt(4.0 * x2);
    return Quat(Eigen::AngleAxisd(a, angle / a));
  }
  const QuatOf<PetscReal> r = small_rotation(lanes::Vector3<PetscReal>{angle.x(), angle.y(), angle.z()}, x2);
  return Quat(r.w, r.x, r.y, r.z);
}

// Raw column pointers of the fields the integrator loops touch. Eigen's SSE stores may alias
// anything, so through the vectors themselves every store would make the compiler reload the
// data pointer of every column (some ten instructions a body and half-kick).
struct BodyRows {
  explicit BodyRows(ParticleStore &store) : BodyRows(store, store.bodies()) {}
  BodyRows(const ParticleStore &store, Bodies &b)
      : owned(store.owned_bodies()), flags(b.flags.data()), mass(b.mass.data()),
        inverse_moment(store.inverse_moments()), moments(b.principal_moments.data()),
        force(b.force.data()), torque(b.torque.data()), position(b.position.data()),
        velocity(b.velocity.data()), orientation(b.orientation.data()),
        angular_momentum(b.angular_momentum.data()), angular_velocity(b.angular_velocity.data()) {}
  PetscInt owned;
  const std::uint8_t *flags;
  const PetscReal *mass, *inverse_moment;
  const Vec3 *moments, *force, *torque;
  Vec3 *position, *velocity;
  Quat *orientation;
  Vec3 *angular_momentum, *angular_velocity;
};

// The product of two unit quaternions is unit to rounding, |r|^2 = 1 + e with e ~ 1e-16:
// one Newton step for 1/sqrt(1 + e), (3 - |r|^2) / 2, is exact to e^2 ~ 1e-32 and keeps
// |q| = 1 as well as dividing by the norm does, without the square root and the division
// (they were 40 % of the kick-drift pass's time at 10,000 spheres: the end of a long
// dependency chain per body; perf). A quaternion farther from unit (set by hand) is
// normalised exactly.
template <class T>
[[gnu::always_inline]] inline auto near_unit(const T &n2) {
  const T e = n2 - 1.0;
  return (e < 1e-8) & (e > -1e-8);
}
template <class T>
[[gnu::always_inline]] inline T newton_unit_scale(const T &n2) {
  return 0.5 * (3.0 - n2);
}

// The drift of an isotropic body: one rotation about omega = L / I by |omega| dt, where
// `dt_over_I` = dt / I. Always inlined: it is the whole rotational drift of a sphere.
[[gnu::always_inline]] inline void rotate_isotropic(Quat *q, const Vec3 &L, PetscReal dt_over_I) {
  const Vec3 angle = L * dt_over_I;
  if (angle.squaredNorm() > 0) {
    Quat r = rotation_by(angle) * *q;
    const PetscReal n2 = r.squaredNorm();
    r.coeffs() *= near_unit(n2) ? newton_unit_scale(n2) : 1.0 / std::sqrt(n2);
    *q = r;
  }
}

// The splitting drift of an anisotropic body (Dullweber, Reich & Leimkuhler 1997).
void rotate_anisotropic(Quat *q, const Vec3 &L, const Vec3 &I, PetscReal dt) {
  Vec3 Lb = q->conjugate() * L;  // body-frame angular momentum
  Quat r = *q;
  // Rotating the body by theta about its axis k turns the body-frame components of the fixed
  // world L by -theta about that axis; L_k itself is unchanged.
  auto rotate_about = [&](int k, PetscReal tau) {
    const PetscReal theta = Lb[k] / I[k] * tau;
    const Vec3 axis = Vec3::Unit(k);
    r = r * Quat(Eigen::AngleAxisd(theta, axis));
    Lb = Eigen::AngleAxisd(-theta, axis) * Lb;
  };
  rotate_about(0, 0.5 * dt);
  rotate_about(1, 0.5 * dt);
  rotate_about(2, dt);
  rotate_about(1, 0.5 * dt);
  rotate_about(0, 0.5 * dt);
  *q = r.normalized();
}

// Always inlined: called per body in both half-kicks; the call cost as much as the kick.
// `sphere`: the body is known to be isotropic (kick_drift_place's free single spheres).
template <bool sphere = false>
[[gnu::always_inline]] inline void kick_angular(const BodyRows &b, PetscInt i, PetscReal h) {
  const Vec3 L = b.angular_momentum[i] + h * b.torque[i];
  b.angular_momentum[i] = L;
  if (sphere || (b.flags[i] & kIsotropic))
    b.angular_velocity[i] = L * b.inverse_moment[i];
  else
    b.angular_velocity[i] = angular_velocity_of(b.orientation[i], L, b.moments[i]);
}

}  // namespace

Vec3 angular_velocity_of(const Quat &q, const Vec3 &L, const Vec3 &I) {
  if (isotropic(I)) return L / I.x();  // spheres: no frame change needed
  const Eigen::Matrix3d R = q.toRotationMatrix();
  return R * (R.transpose() * L).cwiseQuotient(I);
}

void free_rotation(Quat *q, const Vec3 &L, const Vec3 &I, PetscReal dt) {
  if (isotropic(I))
    rotate_isotropic(q, L, dt / I.x());
  else
    rotate_anisotropic(q, L, I, dt);
}

namespace {

// Exactly h (F/m + g): a coupling kick hook doing the same is bit-identical (tested). F/m,
// not F times a stored 1/m: that rounds differently, and the sheared Couette bed's statistics
// (check.segregation_iterated_step) moved past their bounds with it. On a Vec3 or on Rows.
template <class V, class M, class G>
[[gnu::always_inline]] inline V kicked_velocity(const V &v, const V &F, const M &m, const G &g, PetscReal h) {
  return v + h * (F / m + g);
}

// One body's pieces of the passes below, always inlined so that kick_drift fuses them
// (`sphere` as for kick_angular).
template <bool sphere = false>
[[gnu::always_inline]] inline void kick_body(const BodyRows &b, PetscInt i, PetscReal h, const Vec3 &g) {
  b.velocity[i] = kicked_velocity(b.velocity[i], b.force[i], b.mass[i], g, h);
  kick_angular<sphere>(b, i, h);
}

template <bool sphere = false>
[[gnu::always_inline]] inline void drift_body(const BodyRows &b, PetscInt i, PetscReal dt) {
  b.position[i] += dt * b.velocity[i];
  const Vec3 &I = b.moments[i];
  // A free isotropic body keeps omega = L / I; only other bodies turn it with their frame.
  if (sphere || (b.flags[i] & kIsotropic)) {
    rotate_isotropic(&b.orientation[i], b.angular_momentum[i], dt / I.x());
    return;
  }
  rotate_anisotropic(&b.orientation[i], b.angular_momentum[i], I, dt);
  b.angular_velocity[i] = angular_velocity_of(b.orientation[i], b.angular_momentum[i], I);
}

// Gravity as Rows of four bodies.
[[gnu::always_inline]] inline Rows gravity_rows(const Vec3 &g) {
  const Vec3 g4[4] = {g, g, g, g};
  return Rows::load(g4);
}
// Bodies i..i+3 all kicked as kick_body<true> kicks: not frozen, isotropic (their four flag
// bytes tested at once: the masks repeat byte by byte, so the byte order does not matter).
[[gnu::always_inline]] inline bool kicked_as_spheres4(const BodyRows &b, PetscInt i) {
  std::uint32_t flags;
  std::memcpy(&flags, b.flags + i, sizeof flags);
  return (flags & 0x01010101u * (kFrozen | kIsotropic)) == 0x01010101u * kIsotropic;
}
// kick_body<true> of bodies i..i+3 in Rows, written back by store.
struct KickedRows {
  Rows L, v, omega;
  [[gnu::always_inline]] KickedRows(const BodyRows &b, PetscInt i, PetscReal h, const Rows &g)
      : L(Rows::load(b.angular_momentum + i) + h * Rows::load(b.torque + i)),
        v(kicked_velocity(Rows::load(b.velocity + i), Rows::load(b.force + i), spread(load4(b.mass + i)), g, h)),
        omega(L * spread(load4(b.inverse_moment + i))) {}
  void store(const BodyRows &b, PetscInt i) const {
    v.store(b.velocity + i), L.store(b.angular_momentum + i), omega.store(b.angular_velocity + i);
  }
};

// MotionSums accumulated in locals: sums in a struct whose address escapes would go through
// memory every body, a chain of store-to-load latencies.
struct MotionAccumulator {
  PetscReal v2 = 0.0, e = 0.0;
  Vec3 p = Vec3::Zero();
  D4 v2_lanes = {0, 0, 0, 0};  // add4's: the largest speed, unlike the sums, is order-free
  [[gnu::always_inline]] void add(PetscReal m, const Vec3 &v, const Vec3 &L, const Vec3 &omega) {
    const PetscReal s = v.squaredNorm();
    v2 = std::max(v2, s);
    e += energy(m, s, L.dot(omega));
    p += m * v;
  }
  // add for bodies i..i+3 in Rows; the energy and momentum still summed body after body.
  [[gnu::always_inline]] void add4(const D4 &m, const KickedRows &k) {
    const lanes::Vector3<D4> spin = per_body(k.L * k.omega);
    const D4 s = per_body(k.v).squared_norm(), terms = energy(m, s, spin.x + spin.y + spin.z);
    v2_lanes = max_lanes(v2_lanes, s);
    e += terms[0], e += terms[1], e += terms[2], e += terms[3];
    const Rows mv = spread(m) * k.v;
    p.x() += mv.r0[0], p.y() += mv.r0[1], p.z() += mv.r0[2], p.x() += mv.r0[3];
    p.y() += mv.r1[0], p.z() += mv.r1[1], p.x() += mv.r1[2], p.y() += mv.r1[3];
    p.z() += mv.r2[0], p.x() += mv.r2[1], p.y() += mv.r2[2], p.z() += mv.r2[3];
  }
  template <class T>
  [[gnu::always_inline]] static T energy(const T &m, const T &v2, const T &L_omega) {
    return 0.5 * m * v2 + 0.5 * L_omega;
  }
  MotionSums sums() const {
    PetscReal v2_all = v2;
    for (const PetscReal s : {v2_lanes[0], v2_lanes[1], v2_lanes[2], v2_lanes[3]}) v2_all = std::max(v2_all, s);
    return {v2_all, e, p};
  }
};

// The kick of the owned bodies that are not frozen, each followed by after(i).
template <class After>
[[gnu::always_inline]] inline void kick_each(ParticleStore &store, PetscReal h,
                                             const Vec3 &gravity, After &&after) {
  const BodyRows b(store);
  const Vec3 g = gravity;  // a copy: the stores may alias the caller's vector
  for (PetscInt i = 0; i < b.owned; ++i) {
    if (!(b.flags[i] & kFrozen)) kick_body(b, i, h, g);
    after(b, i);
  }
}

}  // namespace

void kick(ParticleStore &store, PetscReal h, const Vec3 &gravity) {
  kick_each(store, h, gravity, [](const BodyRows &, PetscInt) {});
}

namespace {

// kick_sums in D4 packets, always inlined into the AVX2 and the baseline function.
[[gnu::always_inline]] inline MotionSums kick_sums_in_packets(ParticleStore &store, PetscReal h,
                                                              const Vec3 &gravity) {
  const BodyRows b(store);
  const Vec3 g = gravity;
  const Rows g4 = gravity_rows(g);
  MotionAccumulator sum;
  for (PetscInt i = 0; i < b.owned;) {
    if (i + 4 <= b.owned && kicked_as_spheres4(b, i)) {
      const KickedRows k(b, i, h, g4);
      k.store(b, i);
      sum.add4(load4(b.mass + i), k);
      i += 4;
      continue;
    }
    if (!(b.flags[i] & kFrozen)) kick_body(b, i, h, g);
    sum.add(b.mass[i], b.velocity[i], b.angular_momentum[i], b.angular_velocity[i]);
    ++i;
  }
  return sum.sums();
}
[[gnu::target("avx2")]] MotionSums kick_sums_avx2(ParticleStore &store, PetscReal h, const Vec3 &gravity) {
  return kick_sums_in_packets(store, h, gravity);
}

}  // namespace

MotionSums kick_sums(ParticleStore &store, PetscReal h, const Vec3 &gravity) {
  if (lanes::packets() == lanes::Packets::kAvx2) return kick_sums_avx2(store, h, gravity);
  return kick_sums_in_packets(store, h, gravity);
}

MotionSums motion_sums(const Bodies &b, PetscInt owned) {
  const PetscReal *mass = b.mass.data();
  const Vec3 *v = b.velocity.data(), *L = b.angular_momentum.data(), *omega = b.angular_velocity.data();
  MotionAccumulator sum;
  for (PetscInt i = 0; i < owned; ++i) sum.add(mass[i], v[i], L[i], omega[i]);
  return sum.sums();
}

void kick_rotation(ParticleStore &store, PetscReal h) {
  const BodyRows b(store);
  for (PetscInt i = 0; i < b.owned; ++i)
    if (!(b.flags[i] & kFrozen)) kick_angular(b, i, h);
}

void drift(ParticleStore &store, PetscReal dt) {
  const BodyRows b(store);
  for (PetscInt i = 0; i < b.owned; ++i)
    if (!(b.flags[i] & kFrozen)) drift_body(b, i, dt);
}

void kick_drift(ParticleStore &store, PetscReal h, const Vec3 &gravity, PetscReal dt) {
  const BodyRows b(store);
  const Vec3 g = gravity;
  for (PetscInt i = 0; i < b.owned; ++i) {
    if (b.flags[i] & kFrozen) continue;
    kick_body(b, i, h, g);
    drift_body(b, i, dt);
  }
}

namespace {

// kick_drift_place's body i that is not a free single sphere: frozen, a clump, or a single
// sphere with anisotropic moments. Not inlined: the loop over a pour's spheres stays small.
[[gnu::noinline]] void kick_drift_place_other(ParticleStore &store, const BodyRows &b, PetscInt i,
                                              PetscReal h, const Vec3 &g, PetscReal dt,
                                              const Vec3 *reference, PetscReal *moved2) {
  if (!(b.flags[i] & kFrozen)) {
    kick_body(b, i, h, g);
    drift_body(b, i, dt);
  }
  Bodies &bodies = store.bodies();
  bodies.force[i].setZero();
  bodies.torque[i].setZero();
  const Vec3 *sphere = store.spheres().position.data();
  const PetscInt s = bodies.first_sphere[i], end = s + bodies.sphere_count[i];
  if (end - s == 1)  // a single sphere sits at its body's centre
    store.spheres().position[s] = b.position[i];
  else
    store.update_spheres_of(i);
  if (reference)
    for (PetscInt k = s; k < end; ++k) *moved2 = std::max(*moved2, (sphere[k] - reference[k]).squaredNorm());
}

// kick_drift_place in D4 packets, always inlined into the AVX2 and the baseline function.
[[gnu::always_inline]] inline PetscReal kick_drift_place_in_packets(ParticleStore &store, PetscReal h,
                                                                    const Vec3 &gravity, PetscReal dt,
                                                                    const Vec3 *reference) {
  Bodies &bodies = store.bodies();
  const BodyRows b(store);
  const Vec3 g = gravity;
  const Rows g4 = gravity_rows(g);
  Vec3 *force = bodies.force.data(), *torque = bodies.torque.data();
  const PetscInt *first = bodies.first_sphere.data();
  const std::int32_t *count = bodies.sphere_count.data();
  Vec3 *sphere = store.spheres().position.data();
  PetscReal moved2 = 0.0;
  D4 moved2_lanes = {0, 0, 0, 0};
  // A free single sphere (a pour's every body): one test of its kind instead of four.
  auto free_sphere = [&](PetscInt k) { return (b.flags[k] & (kFrozen | kIsotropic)) == kIsotropic && count[k] == 1; };
  auto one = [&](PetscInt k) {
    if (!free_sphere(k)) {
      kick_drift_place_other(store, b, k, h, g, dt, reference, &moved2);
      return;
    }
    kick_body<true>(b, k, h, g);
    drift_body<true>(b, k, dt);
    // The kick consumed them: zeroed here, the contact pass need not sweep the bodies again.
    force[k].setZero();
    torque[k].setZero();
    const PetscInt s = first[k];
    sphere[s] = b.position[k];  // at its body's centre
    if (reference) moved2 = std::max(moved2, (sphere[s] - reference[s]).squaredNorm());
  };
  // Four free single spheres: kicked as spheres, and four sphere counts of 1 (two words whose
  // halves are 1, in either byte order).
  auto four_free_spheres = [&](PetscInt k) {
    std::uint64_t counts[2];
    std::memcpy(counts, count + k, sizeof counts);
    constexpr std::uint64_t ones = (std::uint64_t{1} << 32) | 1;
    return kicked_as_spheres4(b, k) & (counts[0] == ones) & (counts[1] == ones);
  };
  for (PetscInt i = 0; i < b.owned;) {
    if (!(i + 4 <= b.owned && four_free_spheres(i))) {
      one(i++);
      continue;
    }
    // Their spheres are consecutive, as the bodies are, each of one sphere.
    const PetscInt s = first[i];
    const KickedRows k(b, i, h, g4);
    const D4 I = {b.moments[i].x(), b.moments[i + 1].x(), b.moments[i + 2].x(), b.moments[i + 3].x()};
    const Rows x = Rows::load(b.position + i) + dt * k.v;
    // rotate_isotropic in lanes; a sphere turning too far for the series, or one whose
    // orientation is far from unit, sends all four to the scalar path (nothing is written yet).
    const lanes::Vector3<D4> a = per_body(k.L * spread(dt / I));
    const D4 a2 = a.squared_norm(), x2 = 0.25 * a2;
    const QuatOf<D4> q = load_quats(b.orientation + i);
    const QuatOf<D4> r = product(small_rotation(a, x2), q);
    const D4 n2 = squared_norm(r);
    if (!all((x2 < 1e-4) & near_unit(n2))) {
      one(i), one(i + 1), one(i + 2), one(i + 3);
      i += 4;
      continue;
    }
    const D4 scale = newton_unit_scale(n2);
    const I4 turns = a2 > 0;
    store_quats(b.orientation + i, {turns ? r.x * scale : q.x, turns ? r.y * scale : q.y,
                                    turns ? r.z * scale : q.z, turns ? r.w * scale : q.w});
    k.store(b, i);
    x.store(b.position + i);
    x.store(sphere + s);
    const Rows zero = {};
    zero.store(force + i), zero.store(torque + i);
    if (reference) moved2_lanes = max_lanes(moved2_lanes, per_body(x - Rows::load(reference + s)).squared_norm());
    i += 4;
  }
  for (const PetscReal m : {moved2_lanes[0], moved2_lanes[1], moved2_lanes[2], moved2_lanes[3]})
    moved2 = std::max(moved2, m);
  return moved2;
}
[[gnu::target("avx2")]] PetscReal kick_drift_place_avx2(ParticleStore &store, PetscReal h, const Vec3 &gravity,
                                                        PetscReal dt, const Vec3 *reference) {
  return kick_drift_place_in_packets(store, h, gravity, dt, reference);
}

}  // namespace

PetscReal kick_drift_place(ParticleStore &store, PetscReal h, const Vec3 &gravity, PetscReal dt,
                           const Vec3 *reference) {
  if (lanes::packets() == lanes::Packets::kAvx2) return kick_drift_place_avx2(store, h, gravity, dt, reference);
  return kick_drift_place_in_packets(store, h, gravity, dt, reference);
}

PetscReal drift_bound(const ParticleStore &store, PetscReal dt) {
  const Bodies &b = store.bodies();
  // Single spheres only translate: the largest |v|^2 of them, one square root at the end (the
  // same bound bit for bit, as rounding is monotonic).
  PetscReal bound = 0.0, sphere_v2 = 0.0;
  for (PetscInt i = 0; i < store.owned_bodies(); ++i) {
    if (b.flags[i] & kFrozen) continue;
    if (b.sphere_count[i] == 1) {
      sphere_v2 = std::max(sphere_v2, b.velocity[i].squaredNorm());
      continue;
    }
    PetscReal move = b.velocity[i].norm() * dt;
    const BodyTemplate &t = store.body_template(b.template_index[i]);
    PetscReal reach = 0.0;
    for (const Vec3 &offset : t.sphere_offsets) reach = std::max(reach, offset.norm());
    move += 3.0 * dt * b.angular_momentum[i].norm() / b.principal_moments[i].minCoeff() * reach *
            b.diameter[i];
    bound = std::max(bound, move);
  }
  bound = std::max(bound, std::sqrt(sphere_v2) * dt);
  // Rounding of the drift itself.
  return bound * (1.0 + 1e-9);
}

}  // namespace talus::dem
