// Fluid::keep_state / restore_state (src/flow/fluid_state.cpp), which the iterated smoothed
// drag (include/talus/coupling/smoothed_implicit_drag.hpp) uses to take one fluid step again
// with another exchange source. Run at 1, 2, 3 and 4 ranks by ctest (mpi.npN).
//  - RetakenStepIsTheSameStep: a porous box (eps varying, periodic in x) with a swirl, two
//    steps taken, then the state kept; a step with source S1, the state restored, a step with
//    S2 (which must differ), restored again and a step with S1 again: the same fields as the
//    first take, bit for bit (velocity and pressure), with -flow_viscous explicit and implicit;
//    and the kept state, kept again, is the state it was.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "flow_test_support.hpp"
#include "test_support.hpp"

namespace {

using talus::grid::Vec3;
using talus::test::FluidOnGrid;
using talus::test::ScopedOptions;

// u, v, w and phi: a copy of the fluid's, and the largest difference from it.
class FlowCopy {
 public:
  explicit FlowCopy(const talus::flow::Fluid &fluid) {
    for (std::size_t c = 0; c < 4; ++c) {
      VecDuplicate(field(fluid, c), &copy_[c]);
      VecCopy(field(fluid, c), copy_[c]);
    }
  }
  FlowCopy(const FlowCopy &) = delete;
  FlowCopy &operator=(const FlowCopy &) = delete;
  ~FlowCopy() {
    for (Vec &v : copy_) VecDestroy(&v);
  }
  PetscReal difference(const talus::flow::Fluid &fluid) const {
    PetscReal worst = 0.0;
    for (std::size_t c = 0; c < 4; ++c) {
      Vec d;
      PetscReal norm;
      VecDuplicate(copy_[c], &d);
      VecWAXPY(d, -1.0, copy_[c], field(fluid, c));
      VecNorm(d, NORM_INFINITY, &norm);
      VecDestroy(&d);
      worst = std::max(worst, norm);
    }
    return worst;
  }

 private:
  static Vec field(const talus::flow::Fluid &fluid, std::size_t c) {
    return c < 3 ? fluid.velocity()[c] : fluid.pressure();
  }
  std::array<Vec, 4> copy_{};
};

// A source per unit volume on the fluid's vector DMDA: amplitude * (sin, cos, sin) of the cell.
PetscErrorCode fill_source(const talus::flow::Fluid &fluid, PetscReal amplitude, Vec source) {
  PetscInt xs, ys, zs, xm, ym, zm;
  PetscScalar ****s;
  PetscFunctionBeginUser;
  PetscCall(DMDAGetCorners(fluid.vector_dm(), &xs, &ys, &zs, &xm, &ym, &zm));
  PetscCall(DMDAVecGetArrayDOF(fluid.vector_dm(), source, &s));
  for (PetscInt k = zs; k < zs + zm; ++k)
    for (PetscInt j = ys; j < ys + ym; ++j)
      for (PetscInt i = xs; i < xs + xm; ++i) {
        const PetscReal phase = 0.7 * i + 1.3 * j + 0.4 * k;
        s[k][j][i][0] = amplitude * std::sin(phase);
        s[k][j][i][1] = amplitude * std::cos(phase);
        s[k][j][i][2] = amplitude * std::sin(2 * phase);
      }
  PetscCall(DMDAVecRestoreArrayDOF(fluid.vector_dm(), source, &s));
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace

TEST(FlowState, RetakenStepIsTheSameStep) {
  ScopedOptions o{{"-grid_cells", "8,6,4"}, {"-domain_length", "1,0.75,0.5"},
                  {"-bc_xmin", "periodic"}, {"-bc_xmax", "periodic"},
                  {"-gravity", "0,0,-9.81"}, {"-fluid_rho", "1000"}};
  const PetscReal dt = 2e-3;
  for (const char *viscous : {"explicit", "implicit"}) {
    ScopedOptions v{{"-flow_viscous", viscous}};
    FluidOnGrid f;
    ASSERT_EQ(f.setup(PETSC_COMM_WORLD), 0);
    auto &fluid = f.fluid;
    Vec eps, k, s1, s2;
    ASSERT_EQ(DMCreateGlobalVector(f.grid.cell_dm(), &eps), 0);
    ASSERT_EQ(DMCreateGlobalVector(f.grid.cell_dm(), &k), 0);
    ASSERT_EQ(DMCreateGlobalVector(fluid.vector_dm(), &s1), 0);
    ASSERT_EQ(DMCreateGlobalVector(fluid.vector_dm(), &s2), 0);
    ASSERT_EQ(fluid.set_cell_field(eps, [](const Vec3 &x) { return 0.6 + 0.3 * x[2]; }), 0);
    ASSERT_EQ(fluid.set_cell_field(k, [](const Vec3 &x) { return 5e4 * (1.0 - x[2]); }), 0);
    ASSERT_EQ(fill_source(fluid, 50.0, s1), 0);
    ASSERT_EQ(fill_source(fluid, -80.0, s2), 0);
    ASSERT_EQ(fluid.set_fluid_fraction(eps), 0);
    ASSERT_EQ(fluid.set_velocity([](int c, const Vec3 &x) {
      return c == 0 ? 0.1 * std::sin(2 * PETSC_PI * x[0]) * x[2] : c == 2 ? 0.05 * x[1] : 0.0;
    }), 0);
    ASSERT_EQ(fluid.initialize(), 0);
    ASSERT_EQ(fluid.set_momentum_exchange(s1, k), 0);
    for (int n = 0; n < 2; ++n) ASSERT_EQ(fluid.step(dt), 0);
    const FlowCopy before(fluid);

    ASSERT_EQ(fluid.keep_state(), 0);
    ASSERT_EQ(fluid.step(dt), 0);
    const FlowCopy first(fluid);
    ASSERT_EQ(fluid.restore_state(), 0);
    EXPECT_EQ(before.difference(fluid), 0.0) << viscous;
    ASSERT_EQ(fluid.set_momentum_exchange(s2, k), 0);
    ASSERT_EQ(fluid.step(dt), 0);
    const double changed = first.difference(fluid);
    ASSERT_EQ(fluid.restore_state(), 0);
    ASSERT_EQ(fluid.set_momentum_exchange(s1, k), 0);
    ASSERT_EQ(fluid.step(dt), 0);
    const double retaken = first.difference(fluid);
    const FlowCopy again(fluid);
    PetscPrintf(PETSC_COMM_WORLD,
                "%s viscosity: retaken step differs by %.1e, the step with S2 by %.1e\n",
                viscous, retaken, changed);
    EXPECT_GT(changed, 1e-8) << viscous;
    EXPECT_EQ(retaken, 0.0) << viscous;
    // Kept again (the copies exist: no new ones), the state restored is this one.
    ASSERT_EQ(fluid.keep_state(), 0);
    ASSERT_EQ(fluid.step(dt), 0);
    ASSERT_EQ(fluid.restore_state(), 0);
    EXPECT_EQ(again.difference(fluid), 0.0) << viscous;
    for (Vec *x : {&eps, &k, &s1, &s2}) VecDestroy(x);
  }
}
