// Stability bound of the explicit contact dashpot: the third part of the DEM step limit
// (DemSystem::step_limit), besides the contact (Hertz) time and the Rayleigh time, which say
// nothing about damping.
//
// The DEM step (DemSystem::step) is velocity Verlet whose contact forces are evaluated after
// the drift, with the half-step velocities:
//   v_{n+1/2} = v_n + dt/2 a_n,   x_{n+1} = x_n + dt v_{n+1/2},
//   a_{n+1} = -(k x_{n+1} + c v_{n+1/2}) / M,   v_{n+1} = v_{n+1/2} + dt/2 a_{n+1}.
// For one linear spring-dashpot (k, c) on a mass M, with w^2 = k/M and g = c/M, the state
// (x_{n+1}, v_{n+1/2}) advances by the matrix
//   A = [[1 - w^2 dt^2, dt (1 - g dt)], [-w^2 dt, 1 - g dt]],
//   det A = 1 - g dt,   tr A = 2 - w^2 dt^2 - g dt.
// Both eigenvalues lie inside the unit circle (Jury's conditions |det A| < 1 and
// |tr A| < 1 + det A) if and only if g dt < 2 and w^2 dt^2 + 2 g dt < 4; the second implies
// the first, so the step is stable below
//   dt_c = 4 / (g + sqrt(g^2 + 4 w^2)) = (2 / w) (sqrt(1 + zeta^2) - zeta),
//   zeta = c / (2 sqrt(k M)),
// the central-difference limit with damping (Belytschko, Liu & Moran 2000, "Nonlinear Finite
// Elements for Continua and Structures", chapter 6): w dt < 2 without damping, g dt < 2 for
// a dashpot alone. At dt = dt_c an eigenvalue is -1: the contact rings at the Nyquist
// frequency and grows just above it (tests/unit/dem_dashpot_stability_test.cpp integrates one
// contact with the DEM step on both sides of dt_c).
// Several contacts: a body held by z equal contacts has modes with w^2 up to z w^2 and g up to
// z g (Gershgorin's bound on M^-1 K and M^-1 C, which share their eigenvectors when every
// contact has the same c/k; reached by a sphere between two walls, z = 2, and by the
// alternating mode of a chain), so
//   dt_c(z) = (2 / (sqrt(z) w)) (sqrt(1 + z zeta^2) - sqrt(z) zeta).
// A strongly damped contact (zeta ~ 1) is bounded by its dashpot, dt_c ~ 1/(z g), well before
// its spring: at e = 0.05 the tangential dashpot of Hertz-Mindlin (zeta_t = 1.18, the contact
// point's mass including spin, nu = 0.245) allows 0.105 of the Hertz time for one contact at
// the overlap of a 1 m/s impact.
#pragma once
#include <petscsys.h>

#include <cmath>

namespace talus::dem {

// dt_c(z) above for a spring k (N/m) and dashpot c (N s/m) on the mass M (kg) with z contacts.
inline PetscReal dashpot_critical_step(PetscReal stiffness, PetscReal damping, PetscReal mass,
                                       PetscReal contacts) {
  const PetscReal w = std::sqrt(contacts * stiffness / mass);
  const PetscReal zeta = std::sqrt(contacts) * damping / (2.0 * std::sqrt(stiffness * mass));
  return 2.0 / w / (std::sqrt(1.0 + zeta * zeta) + zeta);  // = (2/w)(sqrt(1+zeta^2) - zeta)
}

}  // namespace talus::dem
