// Fluid fields at particles (include/talus/coupling/interpolation.hpp):
//  - trilinear interpolation reproduces a linear field exactly between cell centres, across a
//    periodic side, and holds the first cell's value within half a cell of a wall;
//  - the cell pressure gradient of a linear pressure is exact in every cell, walls included
//    (one-sided there), so buoyancy is exact up to the walls;
//  - with a momentum source that steps (a bed's ends), the gradient of a pressure that obeys the
//    fluid's face balance (p_R - p_L) / h = R + (X_L + X_R) / 2, X = S / eps, is R + X_i in every
//    cell, walls included: each cell keeps its own drag (the central difference read 3/4 of it
//    in a bed's end cell and 1/4 in the clear cell beside it).
#include <gtest/gtest.h>

#include <functional>

#include "coupling_test_support.hpp"
#include "talus/coupling/interpolation.hpp"

namespace {

using talus::coupling::CellLayout;
using talus::coupling::Vec3;

struct Grid {
  DM dm = nullptr, vdm = nullptr;
  CellLayout layout;
  Grid() {
    EXPECT_EQ(talus::test::make_cell_grid(PETSC_COMM_SELF, {6, 5, 4}, {0.6, 0.5, 0.4},
                                          {true, false, false}, &dm, &layout),
              0);
    EXPECT_EQ(DMDACreateCompatibleDMDA(dm, 3, &vdm), 0);
  }
  ~Grid() {
    DMDestroy(&vdm);
    DMDestroy(&dm);
  }
};

TEST(CouplingInterpolation, TrilinearIsExactForLinearFields) {
  Grid g;
  // f = 1 + 2y + 3z (linear in the wall-bounded axes; constant along the periodic x).
  auto f = [](PetscReal, PetscReal y, PetscReal z) { return 1 + 2 * y + 3 * z; };
  Vec global, local;
  ASSERT_EQ(DMCreateGlobalVector(g.dm, &global), 0);
  ASSERT_EQ(DMCreateLocalVector(g.dm, &local), 0);
  PetscScalar ***a;
  ASSERT_EQ(DMDAVecGetArray(g.dm, global, &a), 0);
  for (PetscInt k = 0; k < 4; ++k)
    for (PetscInt j = 0; j < 5; ++j)
      for (PetscInt i = 0; i < 6; ++i)
        a[k][j][i] = f(g.layout.centre(0, i), g.layout.centre(1, j), g.layout.centre(2, k));
  ASSERT_EQ(DMDAVecRestoreArray(g.dm, global, &a), 0);
  ASSERT_EQ(DMGlobalToLocal(g.dm, global, INSERT_VALUES, local), 0);
  // Inside (between centres), next to the periodic side x = 0 and x = 0.6.
  std::vector<Vec3> x{Vec3(0.27, 0.33, 0.21), Vec3(0.01, 0.12, 0.31), Vec3(0.599, 0.4, 0.1)};
  std::vector<PetscReal> out(3);
  ASSERT_EQ(talus::coupling::interpolate_trilinear(g.layout, local, 1, x, out), 0);
  for (int p = 0; p < 3; ++p) EXPECT_NEAR(out[p], f(x[p][0], x[p][1], x[p][2]), 1e-14) << p;
  // Within half a cell of the wall z = 0: the value at the first centre (z = 0.05).
  std::vector<Vec3> near_wall{Vec3(0.3, 0.25, 0.02)};
  std::vector<PetscReal> w(1);
  ASSERT_EQ(talus::coupling::interpolate_trilinear(g.layout, local, 1, near_wall, w), 0);
  EXPECT_NEAR(w[0], f(0.3, 0.25, 0.05), 1e-14);
  VecDestroy(&global);
  VecDestroy(&local);
}

// Every cell's gradient (all three components) against expected(k), k the z layer.
void expect_gradient(const Grid &g, Vec grad, const std::function<Vec3(PetscInt)> &expected,
                     double tolerance) {
  PetscScalar ****d;
  ASSERT_EQ(DMDAVecGetArrayDOFRead(g.vdm, grad, &d), 0);
  for (PetscInt k = 0; k < 4; ++k)
    for (PetscInt j = 0; j < 5; ++j)
      for (PetscInt i = 0; i < 6; ++i)
        for (int c = 0; c < 3; ++c)
          EXPECT_NEAR(d[k][j][i][c], expected(k)[c], tolerance) << "component " << c << " k " << k;
  ASSERT_EQ(DMDAVecRestoreArrayDOFRead(g.vdm, grad, &d), 0);
}

TEST(CouplingInterpolation, PressureGradientOfLinearPressureIsExactUpToWalls) {
  Grid g;
  Vec p, p_local, grad;
  ASSERT_EQ(DMCreateGlobalVector(g.dm, &p), 0);
  ASSERT_EQ(DMCreateLocalVector(g.dm, &p_local), 0);
  ASSERT_EQ(DMCreateGlobalVector(g.vdm, &grad), 0);
  PetscScalar ***a;
  ASSERT_EQ(DMDAVecGetArray(g.dm, p, &a), 0);
  for (PetscInt k = 0; k < 4; ++k)
    for (PetscInt j = 0; j < 5; ++j)
      for (PetscInt i = 0; i < 6; ++i)
        a[k][j][i] = 1e5 - 250.0 * g.layout.centre(1, j) - 13734.0 * g.layout.centre(2, k);
  ASSERT_EQ(DMDAVecRestoreArray(g.dm, p, &a), 0);
  ASSERT_EQ(DMGlobalToLocal(g.dm, p, INSERT_VALUES, p_local), 0);
  ASSERT_EQ(talus::coupling::cell_pressure_gradient(g.layout, p_local, nullptr, nullptr, grad), 0);
  expect_gradient(
      g, grad, [](PetscInt) { return Vec3(0.0, -250.0, -13734.0); }, 1e-9);
  VecDestroy(&p);
  VecDestroy(&p_local);
  VecDestroy(&grad);
}

TEST(CouplingInterpolation, PressureGradientKeepsEachCellsExchange) {
  Grid g;
  // Along z (walls at both ends): a bed in layers 1-2 (eps 0.4, S_z = -3000 N/m^3) and a looser
  // one in layer 3 (eps 0.7, S_z = -500), clear liquid elsewhere; R = -9810 Pa/m (gravity).
  const PetscReal h = 0.1, R = -9810.0;
  const PetscReal eps_of[4] = {1.0, 0.4, 0.4, 0.7}, source_of[4] = {0.0, -3000.0, -3000.0, -500.0};
  std::vector<PetscReal> pz(4, 2e5);
  for (int k = 1; k < 4; ++k)
    pz[k] =
        pz[k - 1] + h * (R + 0.5 * (source_of[k - 1] / eps_of[k - 1] + source_of[k] / eps_of[k]));
  Vec p, p_local, eps, eps_local, S, S_local, grad;
  ASSERT_EQ(DMCreateGlobalVector(g.dm, &p), 0);
  ASSERT_EQ(DMCreateLocalVector(g.dm, &p_local), 0);
  ASSERT_EQ(DMCreateGlobalVector(g.dm, &eps), 0);
  ASSERT_EQ(DMCreateLocalVector(g.dm, &eps_local), 0);
  ASSERT_EQ(DMCreateGlobalVector(g.vdm, &S), 0);
  ASSERT_EQ(DMCreateLocalVector(g.vdm, &S_local), 0);
  ASSERT_EQ(DMCreateGlobalVector(g.vdm, &grad), 0);
  PetscScalar ***a, ***e, ****s;
  ASSERT_EQ(DMDAVecGetArray(g.dm, p, &a), 0);
  ASSERT_EQ(DMDAVecGetArray(g.dm, eps, &e), 0);
  ASSERT_EQ(DMDAVecGetArrayDOF(g.vdm, S, &s), 0);
  for (PetscInt k = 0; k < 4; ++k)
    for (PetscInt j = 0; j < 5; ++j)
      for (PetscInt i = 0; i < 6; ++i) {
        a[k][j][i] = pz[k];
        e[k][j][i] = eps_of[k];
        s[k][j][i][0] = s[k][j][i][1] = 0.0;
        s[k][j][i][2] = source_of[k];
      }
  ASSERT_EQ(DMDAVecRestoreArray(g.dm, p, &a), 0);
  ASSERT_EQ(DMDAVecRestoreArray(g.dm, eps, &e), 0);
  ASSERT_EQ(DMDAVecRestoreArrayDOF(g.vdm, S, &s), 0);
  ASSERT_EQ(DMGlobalToLocal(g.dm, p, INSERT_VALUES, p_local), 0);
  ASSERT_EQ(DMGlobalToLocal(g.dm, eps, INSERT_VALUES, eps_local), 0);
  ASSERT_EQ(DMGlobalToLocal(g.vdm, S, INSERT_VALUES, S_local), 0);
  ASSERT_EQ(talus::coupling::cell_pressure_gradient(g.layout, p_local, eps_local, S_local, grad),
            0);
  expect_gradient(
      g, grad, [&](PetscInt k) { return Vec3(0.0, 0.0, R + source_of[k] / eps_of[k]); }, 1e-8);
  for (Vec *v : {&p, &p_local, &eps, &eps_local, &S, &S_local, &grad}) VecDestroy(v);
}

}  // namespace
