// Crank-Nicolson viscous operator per velocity component (see
// include/talus/flow/viscous_solver.hpp).
#include "talus/flow/viscous_solver.hpp"

#include "talus/core/log.hpp"
#include "talus/flow/viscous.hpp"

namespace talus::flow {

namespace {

bool inside(const Box &b, const Index &p) {
  for (int d = 0; d < 3; ++d)
    if (p[d] < b.lo[d] || p[d] >= b.hi[d]) return false;
  return true;
}

}  // namespace

ViscousSolver::~ViscousSolver() { (void)destroy(); }

PetscErrorCode ViscousSolver::destroy() {
  PetscFunctionBeginUser;
  for (int c = 0; c < 3; ++c) {
    PetscCall(KSPDestroy(&ksp_[c]));
    PetscCall(MatDestroy(&A_[c]));
    PetscCall(DMDestroy(&dm_[c]));
  }
  // The next solve assembles again, whatever the coefficients' stamps.
  stamps_ = {};
  dt_ = -1.0;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode ViscousSolver::setup(const grid::Grid &grid, const std::array<Box, 3> &faces) {
  PetscFunctionBeginUser;
  PetscCall(destroy());
  grid_ = &grid;
  faces_ = faces;
  PetscCall(log::event("FluidViscSetup", &setup_event_));
  PetscCall(log::event("FluidViscSolve", &solve_event_));
  for (int c = 0; c < 3; ++c) {
    if (grid.flat(c)) continue;
    DMBoundaryType type[3];
    PetscInt size[3], procs[3];
    const PetscInt *ranges[3];
    PetscCall(DMDAGetInfo(grid.face_dm(c), nullptr, &size[0], &size[1], &size[2], &procs[0],
                          &procs[1], &procs[2], nullptr, nullptr, &type[0], &type[1], &type[2],
                          nullptr));
    PetscCall(DMDAGetOwnershipRanges(grid.face_dm(c), &ranges[0], &ranges[1], &ranges[2]));
    PetscCall(DMDACreate3d(grid.comm(), type[0], type[1], type[2], DMDA_STENCIL_STAR, size[0],
                           size[1], size[2], procs[0], procs[1], procs[2], 1, 1, ranges[0],
                           ranges[1], ranges[2], &dm_[c]));
    PetscCall(DMSetUp(dm_[c]));
    PetscCall(DMCreateMatrix(dm_[c], &A_[c]));
    PetscCall(KSPCreate(grid.comm(), &ksp_[c]));
    PetscCall(KSPSetOptionsPrefix(ksp_[c], "viscous_"));
    PetscCall(KSPSetType(ksp_[c], KSPGMRES));
    PetscCall(KSPSetTolerances(ksp_[c], 1e-12, 1e-50, PETSC_DEFAULT, 500));
    PetscCall(KSPSetInitialGuessNonzero(ksp_[c], PETSC_TRUE));
    PetscCall(KSPSetFromOptions(ksp_[c]));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

// Walks the stencil of L u_c = sum_d [mu_+ (u_+ - u_p) - mu_- (u_p - u_-)] / h_d^2 at face p:
// entry(q, a) for a term a u_q with u_q unknown, face(q, a) for a known boundary face value u_q,
// wall(v) for a constant from a wall or inflow value.
template <class Entry, class Face, class Wall>
void ViscousSolver::visit_row(int c, const Index &p, const View &mu, Entry entry, Face face,
                              Wall wall) const {
  const grid::Grid &g = *grid_;
  for (int d = 0; d < 3; ++d) {
    if (g.flat(d)) continue;
    const PetscReal h2 = g.spacing()[d] * g.spacing()[d];
    for (int s = -1; s <= 1; s += 2) {
      const Index q = shifted(p, d, s);
      if (d == c) {
        // Normal stress at the cell between faces p and q.
        const PetscReal a = mu(s > 0 ? p : q) / h2;
        entry(p, -a);
        if (!g.periodic(c) && (q[c] == 0 || q[c] == g.cells()[c]))
          face(q, a);
        else
          entry(q, a);
        continue;
      }
      const PetscReal a = edge_viscosity(mu, s > 0 ? p : q, c, d) / h2;
      if (g.periodic(d) || (q[d] >= 0 && q[d] < g.cells()[d])) {
        entry(p, -a);
        entry(q, a);
        continue;
      }
      // Outside the box: the ghost of grid::Grid::velocity_to_local. Wall or inflow: quadratic
      // through the side's value b, u_q = 8/3 b - 2 u_p + 1/3 u_{p - s e_d}; otherwise zero
      // gradient, no flux.
      const grid::Boundary &b = g.boundary(2 * d + (s > 0));
      if (b.type == grid::BoundaryType::wall || b.type == grid::BoundaryType::inflow) {
        entry(p, -3.0 * a);
        entry(shifted(p, d, -s), a / 3.0);
        wall(a * 8.0 / 3.0 * b.velocity[c]);
      }
    }
  }
}

void ViscousSolver::add_explicit_part(int c, const View &u, const View &mu, PetscReal dt,
                                      const View &rhs) const {
  for_each(faces_[c], [&](const Index &p) {
    PetscReal sum = 0.0;
    visit_row(
        c, p, mu, [&](const Index &q, PetscReal a) { sum += (1.0 - theta) * a * u(q); },
        [&](const Index &q, PetscReal a) { sum += a * u(q); }, [&](PetscReal v) { sum += v; });
    rhs(p) += dt * sum;
  });
}

PetscErrorCode ViscousSolver::assemble(int c, const View &mu, const FaceCoefficients &face) {
  Box owned;
  PetscFunctionBeginUser;
  PetscCall(owned_box(dm_[c], &owned));
  PetscCall(MatZeroEntries(A_[c]));
  PetscErrorCode ierr = PETSC_SUCCESS;
  for_each(owned, [&](const Index &p) {
    MatStencil row{}, cols[13]{};
    PetscScalar values[13];
    auto stencil = [](const Index &q) {
      MatStencil m{};
      m.i = q[0];
      m.j = q[1];
      m.k = q[2];
      return m;
    };
    row = cols[0] = stencil(p);
    int n = 1;
    if (inside(faces_[c], p)) {
      values[0] = face.effective_density(p, c);
      visit_row(
          c, p, mu,
          [&](const Index &q, PetscReal a) {
            cols[n] = stencil(q);
            values[n++] = -theta * face.dt * a;
          },
          [](const Index &, PetscReal) {}, [](PetscReal) {});
    } else {
      values[0] = 1.0;  // a boundary face: u* keeps its value
    }
    if (!ierr) ierr = MatSetValuesStencil(A_[c], 1, &row, n, cols, values, ADD_VALUES);
  });
  PetscCall(ierr);
  PetscCall(MatAssemblyBegin(A_[c], MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(A_[c], MAT_FINAL_ASSEMBLY));
  PetscCall(KSPSetOperators(ksp_[c], A_[c], A_[c]));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode ViscousSolver::update(const ViscousCoefficients &k, const View &mu,
                                     const FaceCoefficients &face) {
  std::array<VecStamp, 5> stamps;
  PetscFunctionBeginUser;
  iterations_ = 0;
  const Vec fields[5] = {k.mu, k.nu_t, k.rho, k.eps, k.drag};
  for (int f = 0; f < 5; ++f) PetscCall(VecStamp::of(fields[f], &stamps[f]));
  if (stamps == stamps_ && k.dt == dt_) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(PetscLogEventBegin(setup_event_, 0, 0, 0, 0));
  for (int c = 0; c < 3; ++c)
    if (A_[c]) PetscCall(assemble(c, mu, face));
  PetscCall(PetscLogEventEnd(setup_event_, 0, 0, 0, 0));
  stamps_ = stamps;
  dt_ = k.dt;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode ViscousSolver::solve(int c, Vec rhs, Vec u, PetscInt step) {
  KSPConvergedReason reason;
  PetscInt its;
  PetscReal residual;
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(solve_event_, 0, 0, 0, 0));
  PetscCall(KSPSolve(ksp_[c], rhs, u));
  PetscCall(KSPGetConvergedReason(ksp_[c], &reason));
  PetscCall(KSPGetIterationNumber(ksp_[c], &its));
  PetscCall(KSPGetResidualNorm(ksp_[c], &residual));
  PetscCheck(reason > 0, grid_->comm(), PETSC_ERR_NOT_CONVERGED,
             "At step %" PetscInt_FMT " the implicit viscous solve for velocity component %c "
             "diverged: %s after %" PetscInt_FMT " iterations, residual norm %g. Check the "
             "velocity for a blow-up (lower -cfl or -dt_max) or the solver settings "
             "(-viscous_ksp_*, -viscous_pc_*).",
             step, "uvw"[c], KSPConvergedReasons[reason], its, (double)residual);
  iterations_ += its;
  PetscCall(PetscLogEventEnd(solve_event_, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace talus::flow
