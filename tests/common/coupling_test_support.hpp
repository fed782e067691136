// Cell DMDAs for the coupling tests, laid out as talus::grid::Grid lays out its cell DMDA
// (dof 1, box stencil of width 2), so the coupling can be tested before and without the grid;
// and ExchangeScene, a serial grid with a MomentumExchange and its vectors.
#pragma once
#include <petscdmda.h>

#include <gtest/gtest.h>

#include <array>

#include "talus/coupling/cell_layout.hpp"
#include "talus/coupling/exchange.hpp"

namespace talus::test {

// A cell DMDA of `cells` over the box [origin, origin + length], periodic where asked, and its
// layout. Destroy the DM with DMDestroy.
inline PetscErrorCode make_cell_grid(MPI_Comm comm, std::array<PetscInt, 3> cells,
                                     std::array<PetscReal, 3> length, std::array<bool, 3> periodic,
                                     DM *dm, coupling::CellLayout *layout,
                                     std::array<PetscReal, 3> origin = {0, 0, 0}) {
  PetscFunctionBeginUser;
  auto bt = [&](int d) { return periodic[d] ? DM_BOUNDARY_PERIODIC : DM_BOUNDARY_GHOSTED; };
  PetscCall(DMDACreate3d(comm, bt(0), bt(1), bt(2), DMDA_STENCIL_BOX, cells[0], cells[1], cells[2],
                         PETSC_DECIDE, PETSC_DECIDE, PETSC_DECIDE, 1, 2, nullptr, nullptr, nullptr,
                         dm));
  PetscCall(DMSetUp(*dm));
  std::array<PetscReal, 3> h;
  for (int d = 0; d < 3; ++d) h[d] = length[d] / cells[d];
  PetscCall(coupling::CellLayout::create(*dm, origin, h, layout));
  PetscFunctionReturn(PETSC_SUCCESS);
}

// A serial cell grid with an exchange set up from `options` and the vectors it works on.
struct ExchangeScene {
  DM dm = nullptr;
  coupling::CellLayout layout;
  Vec eps = nullptr, pressure = nullptr, pressure_local = nullptr, velocity = nullptr,
      velocity_local = nullptr, source = nullptr, coefficient = nullptr;
  coupling::MomentumExchange exchange;
  ExchangeScene(std::array<PetscInt, 3> cells, std::array<PetscReal, 3> length,
        std::array<bool, 3> periodic, const char *options) {
    PetscOptionsInsertString(nullptr, options);
    EXPECT_EQ(make_cell_grid(PETSC_COMM_SELF, cells, length, periodic, &dm, &layout),
              0);
    EXPECT_EQ(exchange.set_from_options(PETSC_COMM_SELF), 0);
    EXPECT_EQ(exchange.setup(layout), 0);
    DMCreateGlobalVector(dm, &eps);
    DMCreateGlobalVector(dm, &pressure);
    DMCreateGlobalVector(dm, &coefficient);
    DMCreateLocalVector(dm, &pressure_local);
    DMCreateGlobalVector(exchange.vector_dm(), &velocity);
    DMCreateGlobalVector(exchange.vector_dm(), &source);
    DMCreateLocalVector(exchange.vector_dm(), &velocity_local);
    PetscOptionsClear(nullptr);
  }
  ~ExchangeScene() {
    for (Vec *v :
         {&eps, &pressure, &pressure_local, &velocity, &velocity_local, &source, &coefficient})
      VecDestroy(v);
    DMDestroy(&dm);
  }
  // Hydrostatic pressure rho_f |g| (top - z) in every cell.
  void hydrostatic(PetscReal rho_f, PetscReal g) {
    PetscScalar ***p;
    DMDAVecGetArray(dm, pressure, &p);
    const PetscReal top = layout.origin[2] + layout.cells[2] * layout.spacing[2];
    for (PetscInt k = 0; k < layout.cells[2]; ++k)
      for (PetscInt j = 0; j < layout.cells[1]; ++j)
        for (PetscInt i = 0; i < layout.cells[0]; ++i)
          p[k][j][i] = rho_f * g * (top - layout.centre(2, k));
    DMDAVecRestoreArray(dm, pressure, &p);
  }
  void to_local() {
    DMGlobalToLocal(dm, pressure, INSERT_VALUES, pressure_local);
    DMGlobalToLocal(exchange.vector_dm(), velocity, INSERT_VALUES, velocity_local);
  }
};

}  // namespace talus::test
