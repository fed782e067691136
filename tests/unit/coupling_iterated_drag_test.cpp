// The smoothed implicit drag of -coupling_fluid_drag reaction_iterated
// (include/talus/coupling/smoothed_implicit_drag.hpp) against a model fluid solved exactly:
// staggered as the projection solver (faces take the means of the cells beside them), with
// eps rho / dt + K on the faces and a force b + S + s, i.e. the reaction_local step with a rest
// force b and the take's source. A periodic box, a bed (lower half: eps = 0.45, K dt / rho
// 30-150 at random) under clear liquid (eps = 1, K = 0), random u^n, b and S, smoothing length
// 2 cells. The takes (FGMRES over the takes, rtol 1e-6) must reach the fixed point where the
// fluid's S + K (u^n - U) + s is S + G [K (u^n - U)], checked with G applied by the exchange's
// own smoother to the final U (to 1e-5 of |S| + |G K (u^n - U)|), and the correction s must sum
// to zero over the cells (G conserves: to 1e-9 of sum |K (u^n - U)|). Measured: 32 takes (30
// FGMRES iterations). A step given too few takes (-coupling_iterated_max_takes 8) stops with
// PETSC_ERR_NOT_CONVERGED after at most 8. A
// zero smoothing length is refused (PETSC_ERR_USER_INPUT).
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "coupling_test_support.hpp"

namespace {

// The bed and its model fluid; `options` for the exchange (the takes' tolerances).
struct ModelBed {
  talus::test::ExchangeScene s;
  const PetscReal rho = 1000, dt = 1e-2;
  Vec b = nullptr, un = nullptr, velocity = nullptr, work = nullptr;  // velocity: last take's U
  Vec k_cell = nullptr;
  talus::coupling::SmoothedImplicitDrag::Take take;

  explicit ModelBed(const std::string &options)
      : s({12, 6, 10}, {0.12, 0.06, 0.10}, {true, true, true},
          ("-coupling_smoothing_length 0.02 -coupling_fluid_drag reaction_iterated " + options)
              .c_str()) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<PetscReal> u(0.0, 1.0);
    EXPECT_EQ(VecDuplicate(s.velocity, &b), 0);
    EXPECT_EQ(VecDuplicate(s.velocity, &un), 0);
    EXPECT_EQ(VecDuplicate(s.velocity, &velocity), 0);
    EXPECT_EQ(VecDuplicate(s.coefficient, &work), 0);
    k_cell = s.coefficient;
    {
      PetscScalar ***k, ***e, ****bb, ****uu, ****ss;
      DMDAVecGetArray(s.dm, k_cell, &k);
      DMDAVecGetArray(s.dm, s.eps, &e);
      DMDAVecGetArrayDOF(s.exchange.vector_dm(), b, &bb);
      DMDAVecGetArrayDOF(s.exchange.vector_dm(), un, &uu);
      DMDAVecGetArrayDOF(s.exchange.vector_dm(), s.source, &ss);
      for (PetscInt kz = 0; kz < 10; ++kz)
        for (PetscInt j = 0; j < 6; ++j)
          for (PetscInt i = 0; i < 12; ++i) {
            const bool bed = kz < 5;
            e[kz][j][i] = bed ? 0.45 : 1.0;
            k[kz][j][i] = bed ? rho / dt * (30 + 120 * u(rng)) : 0.0;
            for (int c = 0; c < 3; ++c) {
              bb[kz][j][i][c] = 100 * (u(rng) - 0.5);
              uu[kz][j][i][c] = 0.01 * (u(rng) - 0.5);
              ss[kz][j][i][c] = bed ? 200 * (u(rng) - 0.5) : 0.0;
            }
          }
      DMDAVecRestoreArrayDOF(s.exchange.vector_dm(), s.source, &ss);
      DMDAVecRestoreArrayDOF(s.exchange.vector_dm(), un, &uu);
      DMDAVecRestoreArrayDOF(s.exchange.vector_dm(), b, &bb);
      DMDAVecRestoreArray(s.dm, s.eps, &e);
      DMDAVecRestoreArray(s.dm, k_cell, &k);
    }
    EXPECT_EQ(s.exchange.iterated_drag().begin_step(k_cell, s.eps, rho, dt, 0.0, un, s.source),
              0);
    // The model fluid, staggered as the projection solver is: component c lives on the faces
    // normal to axis c, which take the means of the two cells beside them of the force
    // f = b + S + s and of eps rho / dt + K; U_c is the mean of a cell's two faces.
    //   u_f - u^n_f = mean(f) / mean(eps rho / dt + K),   U_c = u^n_c + mean_faces(u_f - u^n_f).
    take = [&](Vec source, Vec answer) -> PetscErrorCode {
      const PetscScalar ***k, ***e, ****bb, ****uu, ****src;
      PetscScalar ****vv;
      DMDAVecGetArrayRead(s.dm, k_cell, &k);
      DMDAVecGetArrayRead(s.dm, s.eps, &e);
      DMDAVecGetArrayDOFRead(s.exchange.vector_dm(), b, &bb);
      DMDAVecGetArrayDOFRead(s.exchange.vector_dm(), un, &uu);
      DMDAVecGetArrayDOFRead(s.exchange.vector_dm(), source, &src);
      DMDAVecGetArrayDOF(s.exchange.vector_dm(), answer, &vv);
      const PetscInt n[3] = {12, 6, 10};
      auto face_change = [&](int c, PetscInt i, PetscInt j, PetscInt kz) {  // face below cell
        PetscInt m[3] = {i, j, kz};
        m[c] = (m[c] + n[c] - 1) % n[c];
        const PetscReal force = 0.5 * (bb[kz][j][i][c] + src[kz][j][i][c] +
                                       bb[m[2]][m[1]][m[0]][c] + src[m[2]][m[1]][m[0]][c]);
        const PetscReal mass = 0.5 * (e[kz][j][i] * rho / dt + k[kz][j][i] +
                                      e[m[2]][m[1]][m[0]] * rho / dt + k[m[2]][m[1]][m[0]]);
        return force / mass;
      };
      for (PetscInt kz = 0; kz < n[2]; ++kz)
        for (PetscInt j = 0; j < n[1]; ++j)
          for (PetscInt i = 0; i < n[0]; ++i)
            for (int c = 0; c < 3; ++c) {
              PetscInt p[3] = {i, j, kz};
              p[c] = (p[c] + 1) % n[c];
              vv[kz][j][i][c] = uu[kz][j][i][c] + 0.5 * (face_change(c, i, j, kz) +
                                                         face_change(c, p[0], p[1], p[2]));
            }
      DMDAVecRestoreArrayDOF(s.exchange.vector_dm(), answer, &vv);
      DMDAVecRestoreArrayDOFRead(s.exchange.vector_dm(), source, &src);
      DMDAVecRestoreArrayDOFRead(s.exchange.vector_dm(), un, &uu);
      DMDAVecRestoreArrayDOFRead(s.exchange.vector_dm(), b, &bb);
      DMDAVecRestoreArrayRead(s.dm, s.eps, &e);
      DMDAVecRestoreArrayRead(s.dm, k_cell, &k);
      return VecCopy(answer, velocity);
    };
  }
  ~ModelBed() {
    for (Vec *v : {&b, &un, &velocity, &work}) VecDestroy(v);
  }
};

TEST(IteratedDrag, ConvergesToTheSmoothedImplicitStep) {
  ModelBed bed("-coupling_iterated_rtol 1e-6 -coupling_iterated_max_takes 40");
  auto &s = bed.s;
  auto &drag = s.exchange.iterated_drag();
  Vec un = bed.un, velocity = bed.velocity, k_cell = bed.k_cell, work = bed.work;
  ASSERT_EQ(drag.solve(bed.take), 0);
  std::printf("takes %d, residual %.2e\n", (int)drag.takes(), (double)drag.residual());
  EXPECT_LE(drag.takes(), 40);  // measured 32
  // Per component, with G from the smoother: the take's source is S + G [K (u^n - U)] -
  // K (u^n - U) (so that with the fluid's own K (u^n - U) it gets S + G [K (u^n - U)]), to
  // 1e-5 of |S| + |G [K (u^n - U)]|; the correction s sums to zero.
  for (PetscInt c = 0; c < 3; ++c) {
    Vec uc, unc, sc, q, gq, srcc;
    for (Vec *v : {&uc, &unc, &sc, &q, &gq, &srcc}) ASSERT_EQ(VecDuplicate(work, v), 0);
    VecStrideGather(velocity, c, uc, INSERT_VALUES);
    VecStrideGather(un, c, unc, INSERT_VALUES);
    VecStrideGather(s.source, c, sc, INSERT_VALUES);
    VecStrideGather(drag.take_source(), c, srcc, INSERT_VALUES);
    VecWAXPY(q, -1.0, uc, unc);  // u^n - U
    VecPointwiseMult(q, q, k_cell);
    PetscReal kick_abs;
    VecNorm(q, NORM_1, &kick_abs);
    VecCopy(q, gq);
    ASSERT_EQ(s.exchange.smoother().smooth(gq), 0);  // G [K (u^n - U)]
    VecAXPY(srcc, -1.0, sc);                         // s
    PetscScalar correction_sum;
    VecSum(srcc, &correction_sum);
    EXPECT_LE(std::abs(PetscRealPart(correction_sum)), 1e-9 * kick_abs) << "component " << c;
    VecAXPY(srcc, -1.0, gq);  // s - G q + q
    VecAXPY(srcc, 1.0, q);
    PetscReal residual, scale_g, scale_s;
    VecNorm(srcc, NORM_2, &residual);
    VecNorm(gq, NORM_2, &scale_g);
    VecNorm(sc, NORM_2, &scale_s);
    EXPECT_LE(residual, 1e-5 * (scale_g + scale_s)) << "component " << c;
    for (Vec *v : {&uc, &unc, &sc, &q, &gq, &srcc}) VecDestroy(v);
  }
}

// Too few takes: the step stops with PETSC_ERR_NOT_CONVERGED (the message names
// -coupling_iterated_max_takes and -coupling_iterated_rtol) without taking more than allowed.
TEST(IteratedDrag, StopsWhenTheTakesRunOut) {
  ModelBed bed("-coupling_iterated_rtol 1e-6 -coupling_iterated_max_takes 8");
  auto &drag = bed.s.exchange.iterated_drag();
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  const PetscErrorCode ierr = drag.solve(bed.take);
  PetscPopErrorHandler();
  EXPECT_EQ(ierr, PETSC_ERR_NOT_CONVERGED);
  EXPECT_LE(drag.takes(), 8);
}

TEST(IteratedDrag, RefusesNoSmoothing) {
  PetscOptionsInsertString(nullptr, "-coupling_fluid_drag reaction_iterated");
  DM dm;
  talus::coupling::CellLayout layout;
  ASSERT_EQ(talus::test::make_cell_grid(PETSC_COMM_SELF, {4, 4, 4}, {1, 1, 1},
                                        {false, false, false}, &dm, &layout),
            0);
  talus::coupling::MomentumExchange exchange;
  ASSERT_EQ(exchange.set_from_options(PETSC_COMM_SELF), 0);
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  const PetscErrorCode ierr = exchange.setup(layout);
  PetscPopErrorHandler();
  PetscOptionsClear(nullptr);
  EXPECT_EQ(ierr, PETSC_ERR_USER_INPUT);
  DMDestroy(&dm);
}

}  // namespace
