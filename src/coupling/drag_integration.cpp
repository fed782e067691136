// Drag integration schemes over a DEM step; the formulas and why in
// include/talus/coupling/drag_integration.hpp. Covered by tests/unit/drag_integration_test.cpp.
#include "talus/coupling/drag_integration.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "talus/core/options.hpp"

namespace talus::coupling {

const std::vector<std::string> &drag_integration_names() {
  static const std::vector<std::string> names = {"explicit", "implicit", "exponential"};
  return names;
}

PetscErrorCode read_drag_integration(MPI_Comm comm, DragIntegration *scheme) {
  std::string chosen;
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, "", "Integration of the drag over a DEM step", "");
  PetscCall(opt::choice(PetscOptionsObject, "-coupling_drag_integration",
                        "Particle drag update: explicit (unstable for steps above twice the "
                        "particle response time), implicit or exponential (exact)",
                        drag_integration_names(), "exponential", &chosen));
  PetscOptionsEnd();
  const auto &names = drag_integration_names();
  *scheme =
      static_cast<DragIntegration>(std::find(names.begin(), names.end(), chosen) - names.begin());
  PetscFunctionReturn(PETSC_SUCCESS);
}

StepFactors drag_step_factors(DragIntegration scheme, PetscReal h) {
  switch (scheme) {
    case DragIntegration::explicit_euler:
      return {h, 1.0};
    case DragIntegration::implicit_euler:
      return {h / (1.0 + h), 1.0 / (1.0 + h)};
    case DragIntegration::exponential: {
      const PetscReal relax = -std::expm1(-h);  // 1 - e^-h without cancellation at small h
      // (1 - e^-h) / h -> 1 - h/2 as h -> 0; the series avoids 0/0 at h = 0.
      return {relax, h > 1e-8 ? relax / h : 1.0 - 0.5 * h};
    }
  }
  return {0.0, 1.0};
}

void advance_under_drag(DragIntegration scheme, PetscReal dt, std::span<const PetscReal> beta,
                        std::span<const PetscReal> mass,
                        std::span<const Eigen::Vector3d> fluid_velocity,
                        std::span<const Eigen::Vector3d> acceleration,
                        std::span<Eigen::Vector3d> velocity,
                        std::span<Eigen::Vector3d> drag_force) {
  for (std::size_t i = 0; i < velocity.size(); ++i) {
    const StepFactors f = drag_step_factors(scheme, beta[i] * dt / mass[i]);
    const Eigen::Vector3d dv =
        f.relax * (fluid_velocity[i] - velocity[i]) + f.forcing * dt * acceleration[i];
    if (!drag_force.empty()) drag_force[i] = mass[i] * (dv / dt - acceleration[i]);
    velocity[i] += dv;
  }
}

RotationalModes rotational_modes(const Eigen::Vector3d &inertia, const Eigen::Matrix3d &drag) {
  RotationalModes m;
  m.inertia_sqrt = inertia.cwiseSqrt();
  const Eigen::Vector3d inv = m.inertia_sqrt.cwiseInverse();
  const Eigen::Matrix3d a = inv.asDiagonal() * drag * inv.asDiagonal();
  if (a.cwiseAbs().maxCoeff() == 0) return m;  // no drag (a single sphere: r = 0)
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen;
  eigen.computeDirect(a);
  m.vectors = eigen.eigenvectors();
  // A null mode comes out as +-1e-16 of the largest rate: zero it (no drag along it).
  const PetscReal largest = eigen.eigenvalues().cwiseAbs().maxCoeff();
  for (int k = 0; k < 3; ++k)
    m.rate[k] = eigen.eigenvalues()[k] > 1e-12 * largest ? eigen.eigenvalues()[k] : 0.0;
  return m;
}

Eigen::Vector3d advance_rotation_under_drag(DragIntegration scheme, PetscReal h,
                                            const RotationalModes &modes,
                                            const Eigen::Vector3d &torque,
                                            Eigen::Vector3d *omega) {
  const Eigen::Vector3d y0 = modes.vectors.transpose() * omega->cwiseProduct(modes.inertia_sqrt);
  const Eigen::Vector3d g = modes.vectors.transpose() * torque.cwiseQuotient(modes.inertia_sqrt);
  Eigen::Vector3d y1, mean;
  for (int k = 0; k < 3; ++k) {
    const PetscReal lambda = modes.rate[k];
    const StepFactors f = drag_step_factors(scheme, lambda * h);
    y1[k] = y0[k] - f.relax * y0[k] + f.forcing * h * g[k];
    // dy/dt = g - lambda y: the mean y the scheme's drag corresponds to; without drag the
    // mode's mean does not enter any force (omega x r_i = 0 along it).
    mean[k] = lambda > 0 ? (g[k] - (y1[k] - y0[k]) / h) / lambda : 0.5 * (y0[k] + y1[k]);
  }
  *omega = (modes.vectors * y1).cwiseQuotient(modes.inertia_sqrt);
  return (modes.vectors * mean).cwiseQuotient(modes.inertia_sqrt);
}

PetscReal min_response_time(std::span<const PetscReal> beta, std::span<const PetscReal> mass) {
  PetscReal shortest = PETSC_MAX_REAL;
  for (std::size_t i = 0; i < beta.size(); ++i)
    if (beta[i] > 0) shortest = std::min(shortest, mass[i] / beta[i]);
  return shortest;
}

PetscErrorCode check_drag_step(MPI_Comm comm, DragIntegration scheme, PetscReal dt,
                               PetscReal local_min_response_time) {
  PetscReal tau;
  PetscFunctionBeginUser;
  if (scheme != DragIntegration::explicit_euler) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCallMPI(MPI_Allreduce(&local_min_response_time, &tau, 1, MPIU_REAL, MPI_MIN, comm));
  PetscCheck(dt <= 2 * tau, comm, PETSC_ERR_USER_INPUT,
             "The drag integration step %g s (in a coupled run a velocity-Verlet half-kick) "
             "exceeds twice the shortest particle response time %g s, where explicit drag "
             "integration (-coupling_drag_integration explicit) diverges; use "
             "-coupling_drag_integration exponential or implicit, or a DEM step below %g s",
             (double)dt, (double)tau, (double)(4 * tau));
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace talus::coupling
