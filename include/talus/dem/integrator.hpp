// Time integration of rigid bodies: velocity Verlet (kick - drift - kick) for translation, and
// for rotation a kick of the world-frame angular momentum L by the torque followed by the
// exact-in-pieces free-rotor drift of Dullweber, Reich & Leimkuhler (1997, J. Chem. Phys. 107):
// in the principal frame the free rotor H = sum L_k^2 / (2 I_k) is split into rotations about
// the three axes, applied as R1(dt/2) R2(dt/2) R3(dt) R2(dt/2) R1(dt/2). Each piece is an exact
// rotation, so the orientation stays a unit quaternion, L (world) is untouched by the drift and
// |L| is kept to rounding; the scheme is symplectic and time-reversible, so the energy error of
// a torque-free asymmetric top stays bounded, O(dt^2), with no drift. This integrates Euler's
// equations in the body frame (gravel papers 000/001, eq. 5) without their explicit update.
// A body whose three moments are equal (a sphere) rotates about omega in one piece.
// Tests: tests/unit/dem_integrator_test.cpp (asymmetric top: |L| and energy over 1e5 steps;
// intermediate-axis instability; free flight under gravity).
#pragma once
#include <petscsys.h>

#include "talus/dem/particles.hpp"

namespace talus::dem {

// v += h (F/m + g), L += h T for owned bodies that are not frozen; then omega from L. F/m is
// F times the store's 1/m (ParticleStore::inverse_masses), as is a sphere's L / I.
void kick(ParticleStore &store, PetscReal h, const Vec3 &gravity);
// What the velocities at the end of a step give the next step's limit and the time series, over
// the owned bodies (frozen ones included): the largest squared speed, the translational plus
// rotational kinetic energy (m v^2 + L . omega) / 2 and the momentum.
struct MotionSums {
  PetscReal max_speed2 = 0.0;      // m^2/s^2
  PetscReal kinetic_energy = 0.0;  // J
  Vec3 momentum = Vec3::Zero();    // kg m/s
};
MotionSums motion_sums(const Bodies &bodies, PetscInt owned);
// kick fused with motion_sums of the kicked bodies: bit for bit the two calls, in one sweep
// instead of two (the sweeps for the step limit and the time series were 3 % of a pour).
// Like kick_drift_place, it takes runs of four spheres at once in SIMD lanes (AVX2 where the
// CPU has it), each lane in the scalar code's order; the sums stay body after body.
MotionSums kick_sums(ParticleStore &store, PetscReal h, const Vec3 &gravity);
// The rotational part alone, L += h T and omega from L (a coupling kicks the velocity itself).
void kick_rotation(ParticleStore &store, PetscReal h);
// x += dt v and the free-rotor drift of the orientation, for owned bodies that are not frozen.
void drift(ParticleStore &store, PetscReal dt);
// kick(h) then drift(dt) in one pass: bit for bit the same as the two calls (each body's update
// depends on that body alone), with each body's columns read once instead of twice (the two
// passes were a fifth of a pour's instructions and half its L1 read misses).
void kick_drift(ParticleStore &store, PetscReal h, const Vec3 &gravity, PetscReal dt);
// One rank without exchange hooks (DemSystem::step): kick_drift, bit for bit, fused with
// what follows the drift there, so that the owned bodies are swept once instead of four times:
// the owned spheres are placed (ParticleStore::update_owned_spheres), the owned bodies' force
// and torque, consumed by the kick, are zeroed (ParticleStore::zero_forces), and the largest
// squared displacement of an owned sphere from `reference` (the neighbour list's positions at
// its build, indexed like the spheres; null: not wanted) is returned for the staleness test
// (NeighborList::stale_after). Runs of four free single spheres go through SIMD lanes at once,
// bit for bit the body-by-body path (tests/unit/dem_integrator_test.cpp). Covered by the pour
// and impact cases (time series unchanged) and tests/unit/dem_system_test.cpp.
PetscReal kick_drift_place(ParticleStore &store, PetscReal h, const Vec3 &gravity, PetscReal dt,
                           const Vec3 *reference);
// An upper bound on how far any sphere of the owned bodies moves in the next drift(dt), from
// the (kicked) velocities and angular momenta now in the rows: |v| dt for the centre, plus for
// clumps the chord of the rotation, at most 3 dt |L| / I_min times the distance of the
// farthest sphere centre (the five pieces of the free-rotor drift turn by at most |L|/I_min
// times dt/2, dt/2, dt, dt/2, dt/2). Lets parallel runs decide the neighbour-list rebuild
// before the drift (DemSystem::step). Covered by tests/mpi/parallel_fast_body_test.cpp and
// the parallel pour cases (tests/cases/parallel.cmake).
PetscReal drift_bound(const ParticleStore &store, PetscReal dt);
// One free-rotor drift of orientation q (body -> world) with world angular momentum L and
// principal moments I.
void free_rotation(Quat *q, const Vec3 &L, const Vec3 &I, PetscReal dt);
// omega (world) = R I^-1 R^T L.
Vec3 angular_velocity_of(const Quat &q, const Vec3 &L, const Vec3 &I);

}  // namespace talus::dem
