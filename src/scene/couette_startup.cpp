// Scene `couette_startup`: Stokes' first problem in a channel, start-up plane Couette flow,
// through the coupled CFD-DEM solver's fluid part (CoupledBox, no particles): liquid at rest
// between walls y = 0 and y = h, periodic in x and z, the wall y = h (the lid) moving at U
// along x from t = 0. The exact solution (s = h - y, the distance from the lid) is
//   u(y, t) = U (1 - s/h) - (2U/pi) sum_{n>=1} (1/n) sin(n pi s/h) exp(-n^2 pi^2 nu t / h^2)
// (the diffusion equation u_t = nu u_yy with u(h) = U, u(0) = 0, u(y, 0) = 0; e.g. Pozrikidis,
// Introduction to Theoretical and Computational Fluid Dynamics, sec. 6.4).
// Option -couette_startup_fluid_fraction eps (default 1, in (0, 1]): a uniform fixed fluid
// fraction (CoupledBox::matrix_fluid_fraction_, a porous matrix without drag). The
// volume-averaged equations then reduce to the same diffusion equation: continuity gives
// eps div u = -d(eps)/dt = 0; in momentum d(eps rho u)/dt = eps div(tau) + ... eps is a
// constant factor of every term (and the flow is unidirectional, u = u(y, t) e_x, so the
// advection and the pressure gradient vanish), so the solution does not depend on eps; a
// solver that put eps on one side only (superficial against interstitial velocity, or eps
// missing from the stress) would diffuse with nu / eps or nu eps instead.
// Output at t_final: couette_startup.csv (y, u: the mean cell velocity of each layer, u_exact,
// error) and a RESULT line with the L2 (cell mean) and max errors relative to U.
// Cases: cases/verification/couette-startup/couette_startup.opts; tests: tests/cases/couette_startup.cmake
// with tests/verification/couette_startup_check.cpp (orders of convergence in space and time).
#include <algorithm>
#include <cmath>
#include <vector>

#include "talus/core/options.hpp"
#include "talus/flow/stencil.hpp"
#include "talus/io/csv.hpp"
#include "talus/scene/coupled_box.hpp"

namespace talus::scene {

namespace {

class CouetteStartupScene final : public CoupledBox {
 protected:
  PetscErrorCode setup_case() override {
    PetscFunctionBeginUser;
    PetscOptionsBegin(ctx_.comm, "", "Start-up Couette flow", "");
    PetscCall(opt::real(PetscOptionsObject, "-couette_startup_fluid_fraction",
                        "Uniform fixed fluid fraction of the channel (a porous matrix without "
                        "drag)",
                        matrix_fluid_fraction_, &matrix_fluid_fraction_,
                        opt::Range{0.0, 1.0, true, false}));
    PetscOptionsEnd();
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  PetscErrorCode finish_case(PetscReal t) override {
    PetscFunctionBeginUser;
    const PetscInt ny = grid_.cells()[1];
    const PetscReal h = grid_.length()[1], dy = h / ny, y0 = grid_.origin()[1];
    const PetscReal lid = grid_.boundary(3).velocity[0];
    const PetscReal nu = fluid_viscosity() / fluid_density();
    // Layer means of the cell-centred x velocity.
    std::vector<PetscReal> sum(2 * ny, 0.0);
    PetscCall(fluid_.cell_velocity(cell_velocity_));
    flow::Box owned;
    PetscCall(flow::owned_box(fluid_.vector_dm(), &owned));
    PetscScalar ****u;
    PetscCall(DMDAVecGetArrayDOFRead(fluid_.vector_dm(), cell_velocity_, &u));
    for (PetscInt k = owned.lo[2]; k < owned.hi[2]; ++k)
      for (PetscInt j = owned.lo[1]; j < owned.hi[1]; ++j)
        for (PetscInt i = owned.lo[0]; i < owned.hi[0]; ++i) {
          sum[j] += PetscRealPart(u[k][j][i][0]);
          sum[ny + j] += 1;
        }
    PetscCall(DMDAVecRestoreArrayDOFRead(fluid_.vector_dm(), cell_velocity_, &u));
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, sum.data(), 2 * ny, MPIU_REAL, MPI_SUM, ctx_.comm));
    std::vector<PetscReal> y(ny), mean(ny), exact(ny), error(ny);
    PetscReal l2 = 0, max = 0;
    for (PetscInt j = 0; j < ny; ++j) {
      y[j] = y0 + (j + 0.5) * dy;
      mean[j] = sum[j] / sum[ny + j];
      const PetscReal s = (y0 + h - y[j]) / h;
      PetscReal series = 0;
      for (int n = 1; n <= 400; ++n)
        series += std::sin(n * PETSC_PI * s) / n * std::exp(-n * n * PETSC_PI * PETSC_PI * nu * t / (h * h));
      exact[j] = lid * (1 - s) - 2 * lid / PETSC_PI * series;
      error[j] = mean[j] - exact[j];
      l2 += error[j] * error[j] / ny;
      max = std::max(max, std::abs(error[j]));
    }
    l2 = std::sqrt(l2) / std::abs(lid);
    max /= std::abs(lid);
    PetscCall(io::write_csv(ctx_.comm, ctx_.output_dir + "/couette_startup.csv",
                            {"y", "u", "u_exact", "error"}, {y, mean, exact, error}));
    PetscCall(PetscPrintf(ctx_.comm,
                          "RESULT couette_startup cells=%" PetscInt_FMT
                          " eps=%g t=%g nu_t_over_h2=%.4g l2_error=%.6e max_error=%.6e\n",
                          ny, (double)matrix_fluid_fraction_, (double)t,
                          (double)(nu * t / (h * h)), (double)l2, (double)max));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
};

}  // namespace

std::unique_ptr<Scene> make_couette_startup() { return std::make_unique<CouetteStartupScene>(); }

}  // namespace talus::scene
