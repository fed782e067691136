// How the drag on a particle is integrated over one DEM step: the choice that decides whether the
// coupling survives particles whose response time is far below the step.
//
// Over a step dt, with the fluid velocity u_f and the other forces (gravity, contacts, pressure
// gradient) per unit mass a held fixed, the particle velocity obeys
//     dv/dt = (u_f - v) / tau + a,      tau = m / beta_p   (beta_p from the drag law),
// and every scheme here is  v' = v + r(h) (u_f - v) + s(h) a dt,  h = dt / tau:
//   explicit     forward Euler             r = h,           s = 1
//                amplification 1 - h: |v - v_inf| GROWS when dt > 2 tau (unstable), oscillates
//                for tau < dt < 2 tau;
//   implicit     backward Euler in drag    r = h / (1 + h), s = 1 / (1 + h)
//                stable for any dt, first order;
//   exponential  exact for constant u_f, a r = 1 - e^-h,       s = (1 - e^-h) / h
//                v' = v_inf + (v - v_inf) e^-h with v_inf = u_f + a tau: stable and exact.
// h = 0 (no drag) gives r = 0, s = 1 in all three: the plain update v' = v + a dt.
//
// The drag force the particle received over the step, which the fluid must lose, is
//     F_drag = m (v' - v) / dt - m a = m (r (u_f - v) / dt + (s - 1) a),
// so the momentum exchange balances to round-off whatever the scheme.
// For a clump, pass the body mass, the sum of its spheres' beta_p and their beta-weighted mean
// fluid velocity; with virtual mass, the mass plus the added mass.
//
// A clump's rotation (advance_rotation_under_drag): in the body (principal) frame, with the
// sphere offsets r_i and the translational velocity v held over the kick,
//     I d(omega)/dt = T - B omega,   T = sum_i r_i x (beta_i (u_i - v) + F_i),
//     B = sum_i beta_i (|r_i|^2 1 - r_i r_i^T)   (symmetric, positive semi-definite),
// the drag of every sphere moving with omega x r_i. In z = I^(1/2) omega the system is
// dz/dt = I^(-1/2) T - A z, A = I^(-1/2) B I^(-1/2) symmetric: along each eigenvector of A
// (rate lambda_k >= 0) it is the scalar equation above with 1/tau = lambda_k, so every scheme
// is applied mode by mode with the same r, s factors (exact per mode with `exponential`,
// stable for any step with `implicit` and `exponential`; explicit needs h <= 2 / lambda_max).
// A mode with lambda = 0 (a dumbbell spinning about its axis) feels no drag at all: then
// omega x r_i = 0 for every sphere. The gyroscopic term and the rotation of the frame within a
// kick are left to the DEM's free-rotor drift. The translation (kick_bodies) then uses the
// sub-step's mean omega, so the coupled 6 x 6 drag is taken as one block Gauss-Seidel sweep:
// both blocks implicit, the cross terms (sum_i beta_i r_i, zero for a symmetric clump) lagged,
// which stays a contraction for h / tau -> infinity (tests/unit/coupling_clump_test.cpp).
//
// Option: -coupling_drag_integration explicit|implicit|exponential (default exponential); with
// explicit, check_drag_step refuses a step above 2 tau before the run goes wrong.
// Covered by tests/unit/drag_integration_test.cpp (the explicit scheme's failure above
// dt = 2 tau and its cure).
#pragma once
#include <petscsys.h>

#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "talus/core/petsc_compat.hpp"

namespace talus::coupling {

enum class DragIntegration { explicit_euler, implicit_euler, exponential };

// Option names, in the order of the enum: "explicit", "implicit", "exponential".
const std::vector<std::string> &drag_integration_names();
PetscErrorCode read_drag_integration(MPI_Comm comm, DragIntegration *scheme);

struct StepFactors {
  PetscReal relax;    // r(h)
  PetscReal forcing;  // s(h)
};
StepFactors drag_step_factors(DragIntegration scheme, PetscReal h);

// Advances every particle's velocity over dt and returns the step-averaged drag force on it
// (see above). All spans have one entry per particle; `drag_force` may be empty if not needed.
void advance_under_drag(DragIntegration scheme, PetscReal dt, std::span<const PetscReal> beta,
                        std::span<const PetscReal> mass,
                        std::span<const Eigen::Vector3d> fluid_velocity,
                        std::span<const Eigen::Vector3d> acceleration,
                        std::span<Eigen::Vector3d> velocity, std::span<Eigen::Vector3d> drag_force);

// Rotational drag modes of a body: principal moments I and the drag tensor B (body frame).
struct RotationalModes {
  Eigen::Vector3d rate = Eigen::Vector3d::Zero();             // lambda_k (1/s), >= 0
  Eigen::Matrix3d vectors = Eigen::Matrix3d::Identity();      // orthonormal eigenvectors of A
  Eigen::Vector3d inertia_sqrt = Eigen::Vector3d::Ones();     // I^(1/2)
  PetscReal fastest() const { return rate.maxCoeff(); }
};
RotationalModes rotational_modes(const Eigen::Vector3d &inertia, const Eigen::Matrix3d &drag);
// Advances the body-frame angular velocity over h under torque T and the modes' drag;
// returns the mean angular velocity over the step that the scheme's drag torque corresponds
// to: the drag torque received is -B times it (as v_mean for the translation).
Eigen::Vector3d advance_rotation_under_drag(DragIntegration scheme, PetscReal h,
                                            const RotationalModes &modes,
                                            const Eigen::Vector3d &torque,
                                            Eigen::Vector3d *omega);

// The shortest particle response time m / beta_p on this rank (PETSC_MAX_REAL without drag).
PetscReal min_response_time(std::span<const PetscReal> beta, std::span<const PetscReal> mass);

// Collective refusal of a step the chosen scheme cannot take: with the explicit scheme a DEM
// step above twice the shortest response time of all ranks stops the run, naming both times and
// the cures (the implicit or exponential scheme, or a smaller step). The other schemes accept
// any step.
PetscErrorCode check_drag_step(MPI_Comm comm, DragIntegration scheme, PetscReal dt,
                               PetscReal local_min_response_time);

}  // namespace talus::coupling
