// Velocity Verlet and the splitting free-rotor drift (see include/talus/dem/integrator.hpp).
#include "talus/dem/integrator.hpp"

#include <algorithm>
#include <cmath>

namespace talus::dem {

namespace {

inline bool isotropic(const Vec3 &I) { return I.x() == I.y() && I.y() == I.z(); }

// The rotation by the vector `angle` (about angle/|angle| by |angle|) as a quaternion. A DEM
// step turns a sphere by a small angle, where the series of cos and sin(x)/x of the half
// angle x are exact to rounding (the first omitted terms are below 1e-20 for x < 0.01), so
// the common case needs no sincos.
[[gnu::always_inline]] inline Quat rotation_by(const Vec3 &angle) {
  const PetscReal x2 = 0.25 * angle.squaredNorm();
  if (x2 >= 1e-4) {
    const PetscReal a = std::sqrt(4.0 * x2);
    return Quat(Eigen::AngleAxisd(a, angle / a));
  }
  // Products with the reciprocals: a division by a constant stays a (slow) division.
  const PetscReal c =
      1.0 - x2 * 0.5 * (1.0 - x2 * (1.0 / 12) * (1.0 - x2 * (1.0 / 30) * (1.0 - x2 * (1.0 / 56))));
  const PetscReal sinc = 1.0 - x2 * (1.0 / 6) * (1.0 - x2 * (1.0 / 20) * (1.0 - x2 * (1.0 / 42)));
  const Vec3 v = 0.5 * sinc * angle;
  return Quat(c, v.x(), v.y(), v.z());
}

// Raw column pointers of the fields the integrator loops touch. Eigen's SSE stores may alias
// anything, so through the vectors themselves every store would make the compiler reload the
// data pointer of every column (some ten instructions a body and half-kick).
struct BodyRows {
  explicit BodyRows(ParticleStore &store) : BodyRows(store, store.bodies()) {}
  BodyRows(const ParticleStore &store, Bodies &b)
      : owned(store.owned_bodies()), flags(b.flags.data()), mass(b.mass.data()),
        inverse_mass(store.inverse_masses()), inverse_moment(store.inverse_moments()),
        moments(b.principal_moments.data()),
        force(b.force.data()), torque(b.torque.data()), position(b.position.data()),
        velocity(b.velocity.data()), orientation(b.orientation.data()),
        angular_momentum(b.angular_momentum.data()), angular_velocity(b.angular_velocity.data()) {}
  PetscInt owned;
  const std::uint8_t *flags;
  const PetscReal *mass, *inverse_mass, *inverse_moment;
  const Vec3 *moments, *force, *torque;
  Vec3 *position, *velocity;
  Quat *orientation;
  Vec3 *angular_momentum, *angular_velocity;
};

// The drift of an isotropic body: one rotation about omega = L / I by |omega| dt, where
// `dt_over_I` = dt / I. Always inlined: it is the whole rotational drift of a sphere.
[[gnu::always_inline]] inline void rotate_isotropic(Quat *q, const Vec3 &L, PetscReal dt_over_I) {
  const Vec3 angle = L * dt_over_I;
  if (angle.squaredNorm() > 0) {
    Quat r = rotation_by(angle) * *q;
    // The product of two unit quaternions is unit to rounding, |r|^2 = 1 + e with e ~ 1e-16:
    // one Newton step for 1/sqrt(1 + e), (3 - |r|^2) / 2, is exact to e^2 ~ 1e-32 and keeps
    // |q| = 1 as well as dividing by the norm does, without the square root and the division
    // (they were 40 % of the kick-drift pass's time at 10,000 spheres: the end of a long
    // dependency chain per body; perf). A quaternion farther from unit (set by hand) is
    // normalised exactly.
    const PetscReal n2 = r.squaredNorm();
    r.coeffs() *= std::abs(n2 - 1.0) < 1e-8 ? 0.5 * (3.0 - n2) : 1.0 / std::sqrt(n2);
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

// One body's pieces of the passes below, always inlined so that kick_drift fuses them
// (`sphere` as for kick_angular).
template <bool sphere = false>
[[gnu::always_inline]] inline void kick_body(const BodyRows &b, PetscInt i, PetscReal h, const Vec3 &g) {
  // Exactly h (F (1/m) + g): a coupling kick hook doing the same is bit-identical (tested).
  b.velocity[i] += h * (b.force[i] * b.inverse_mass[i] + g);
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

// MotionSums accumulated in locals: sums in a struct whose address escapes would go through
// memory every body, a chain of store-to-load latencies.
struct MotionAccumulator {
  PetscReal v2 = 0.0, e = 0.0;
  Vec3 p = Vec3::Zero();
  [[gnu::always_inline]] void add(PetscReal m, const Vec3 &v, const Vec3 &L, const Vec3 &omega) {
    const PetscReal s = v.squaredNorm();
    v2 = std::max(v2, s);
    e += 0.5 * m * s + 0.5 * L.dot(omega);
    p += m * v;
  }
  MotionSums sums() const { return {v2, e, p}; }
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

MotionSums kick_sums(ParticleStore &store, PetscReal h, const Vec3 &gravity) {
  MotionAccumulator sum;
  kick_each(store, h, gravity, [&](const BodyRows &b, PetscInt i) {
    sum.add(b.mass[i], b.velocity[i], b.angular_momentum[i], b.angular_velocity[i]);
  });
  return sum.sums();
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

}  // namespace

PetscReal kick_drift_place(ParticleStore &store, PetscReal h, const Vec3 &gravity, PetscReal dt,
                           const Vec3 *reference) {
  Bodies &bodies = store.bodies();
  const BodyRows b(store);
  const Vec3 g = gravity;
  Vec3 *force = bodies.force.data(), *torque = bodies.torque.data();
  const PetscInt *first = bodies.first_sphere.data();
  const std::int32_t *count = bodies.sphere_count.data();
  Vec3 *sphere = store.spheres().position.data();
  PetscReal moved2 = 0.0;
  for (PetscInt i = 0; i < b.owned; ++i) {
    // A free single sphere (a pour's every body): one test of its kind instead of four.
    if ((b.flags[i] & (kFrozen | kIsotropic)) != kIsotropic || count[i] != 1) {
      kick_drift_place_other(store, b, i, h, g, dt, reference, &moved2);
      continue;
    }
    kick_body<true>(b, i, h, g);
    drift_body<true>(b, i, dt);
    // The kick consumed them: zeroed here, the contact pass need not sweep the bodies again.
    force[i].setZero();
    torque[i].setZero();
    const PetscInt s = first[i];
    sphere[s] = b.position[i];  // at its body's centre
    if (reference) moved2 = std::max(moved2, (sphere[s] - reference[s]).squaredNorm());
  }
  return moved2;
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
