// The volume-averaged flow solver (include/talus/flow/fluid.hpp): fluid fraction eps in
// continuity and momentum, and the semi-implicit momentum exchange S + K (u^n - u^{n+1}).
// Run at 1, 2, 3 and 4 ranks by ctest (mpi.npN). References are exact discrete identities, so
// tolerances are the Poisson tolerance (relative residual 1e-9) or round-off:
//  - UniformFractionEqualsPlainFlow: eps = 0.6 everywhere gives the eps = 1 fields (a fluid at
//    rest over a 1000:1 density jump, Poiseuille flow, a cavity) to 1e-9 of the field scale;
//  - PlugFlowThroughVaryingFraction: steady flow through eps(x), a bed touching the inflow
//    (eps = 0.72 there): the volume flux eps_f u_f is the inflow's superficial U on every face
//    (so the interstitial u = U / eps) to 1e-9 relative (before the inflow was made
//    superficial it was eps_0 U, 28 % short);
//  - TimeVaryingFractionContinuity: eps(x, y, t) prescribed in a closed box with one outflow:
//    div(eps u) = -d(eps)/dt in every cell to 1e-7 of max |d(eps)/dt| (measured ~1e-10);
//  - StiffDragSteadyVelocity: a body force against K dt / (eps rho) = 2e4, S = -K u^n as from
//    fixed particles: stable, steady u = eps rho g / K to round-off; the explicit exchange (S
//    alone) blows up, as it must;
//  - BedPressureGradientIsTheDrag: plug flow through a fixed bed touching the inflow:
//    u = U / eps, dphi/dx = -K u / eps to 1e-9;
//  - PorousStepDropIsTheBedsDrag: a bed of eps 0.383 between clear liquid (a porosity step at
//    both ends, a partly filled top cell): the pressure drop is sum_c h K_c U / eps_c^2, the
//    cells' drag, to 1e-9 (it was 10 % short: the face means of S, K and eps);
//  - MomentumBalanceOneStep: the fluid momentum change over a step equals
//    dt V sum_faces (S_f + K_f (u^n - u^{n+1})) to round-off (1e-12 relative), and to the
//    viscous solver tolerance with -flow_viscous implicit (1e-11 relative).
// The exchange tests run with both -flow_viscous explicit and implicit (K then sits in the
// Crank-Nicolson operator).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "flow_test_support.hpp"
#include "test_support.hpp"

namespace {

using talus::flow::Box;
using talus::flow::Index;
using talus::flow::View;
using talus::grid::Vec3;
using talus::test::FluidOnGrid;
using talus::test::ScopedOptions;
using CellFunction = std::function<PetscReal(const Vec3 &)>;

constexpr double two_pi = 2.0 * PETSC_PI;

double global_max(double local) {
  MPI_Allreduce(MPI_IN_PLACE, &local, 1, MPI_DOUBLE, MPI_MAX, PETSC_COMM_WORLD);
  return local;
}

double global_sum(double local) {
  MPI_Allreduce(MPI_IN_PLACE, &local, 1, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
  return local;
}

Vec3 centre(const talus::grid::Grid &grid, const Index &q) {
  return {grid.cell_centre(0, q[0]), grid.cell_centre(1, q[1]), grid.cell_centre(2, q[2])};
}

// Sets the fluid fraction from a function of the cell centre.
PetscErrorCode set_fraction(FluidOnGrid &f, const CellFunction &eps) {
  Vec v;
  PetscFunctionBeginUser;
  PetscCall(DMCreateGlobalVector(f.grid.cell_dm(), &v));
  PetscCall(f.fluid.set_cell_field(v, eps));
  PetscCall(f.fluid.set_fluid_fraction(v));
  PetscCall(VecDestroy(&v));
  PetscFunctionReturn(PETSC_SUCCESS);
}

// The owned values of u, v, w and phi, in storage order.
std::vector<double> owned_values(const talus::flow::Fluid &fluid) {
  std::vector<double> values;
  std::vector<Vec> fields(fluid.velocity().begin(), fluid.velocity().end());
  fields.push_back(fluid.pressure());
  for (Vec v : fields) {
    const PetscScalar *a;
    PetscInt n;
    VecGetLocalSize(v, &n);
    VecGetArrayRead(v, &a);
    values.insert(values.end(), a, a + n);
    VecRestoreArrayRead(v, &a);
  }
  return values;
}

// Runs `steps` steps of dt on a fluid built from the current options with uniform eps; the
// optional `density` sets rho before initialize().
std::vector<double> run_uniform_fraction(PetscReal eps, int steps, PetscReal dt,
                                         const CellFunction &density = nullptr) {
  FluidOnGrid f;
  EXPECT_EQ(f.setup(PETSC_COMM_WORLD), 0);
  if (density) {
    EXPECT_EQ(f.fluid.set_cell_field(f.fluid.density(), density), 0);
  }
  EXPECT_EQ(set_fraction(f, [&](const Vec3 &) { return eps; }), 0);
  EXPECT_EQ(f.fluid.initialize(), 0);
  for (int n = 0; n < steps; ++n) EXPECT_EQ(f.fluid.step(dt), 0);
  return owned_values(f.fluid);
}

void expect_same_flow(const char *name, PetscReal dt, int steps,
                      const CellFunction &density = nullptr) {
  const auto plain = run_uniform_fraction(1.0, steps, dt, density);
  const auto porous = run_uniform_fraction(0.6, steps, dt, density);
  ASSERT_EQ(plain.size(), porous.size());
  double worst = 0.0, scale = 0.0;
  for (std::size_t n = 0; n < plain.size(); ++n) {
    worst = std::max(worst, std::abs(plain[n] - porous[n]));
    scale = std::max(scale, std::abs(plain[n]));
  }
  worst = global_max(worst);
  scale = global_max(scale);
  PetscPrintf(PETSC_COMM_WORLD, "%-10s eps 0.6 against 1: largest difference %.2e of %.3g\n",
              name, worst / scale, scale);
  EXPECT_LE(worst, 1e-9 * scale) << name;
}

}  // namespace

TEST(FlowPorous, UniformFractionEqualsPlainFlow) {
  {  // water under air at rest: the hydrostatic pressure and a zero velocity
    ScopedOptions o{{"-grid_cells", "8,8,1"},        {"-domain_length", "1,1,0.125"},
                    {"-bc_zmin", "periodic"},        {"-bc_zmax", "periodic"},
                    {"-gravity", "0,-9.81,0"}};
    expect_same_flow("at rest", 1e-3, 20, [](const Vec3 &x) { return x[1] < 0.5 ? 1000 : 1; });
  }
  {  // plane Poiseuille flow from rest
    ScopedOptions o{{"-grid_cells", "8,8,1"}, {"-domain_length", "1,1,0.125"},
                    {"-bc_xmin", "periodic"}, {"-bc_xmax", "periodic"},
                    {"-bc_zmin", "periodic"}, {"-bc_zmax", "periodic"},
                    {"-fluid_rho", "1"},      {"-fluid_mu", "1"},
                    {"-gravity", "8,0,0"}};
    expect_same_flow("Poiseuille", 2e-3, 100);
  }
  {  // a lid-driven cavity: a flow with a pressure
    ScopedOptions o{{"-grid_cells", "16,16,1"},      {"-domain_length", "1,1,0.0625"},
                    {"-bc_zmin", "periodic"},        {"-bc_zmax", "periodic"},
                    {"-bc_ymax_velocity", "1,0,0"},  {"-fluid_rho", "1"},
                    {"-fluid_mu", "0.01"},           {"-gravity", "0,0,0"}};
    expect_same_flow("cavity", 5e-3, 20);
  }
}

TEST(FlowPorous, PlugFlowThroughVaryingFraction) {
  ScopedOptions o{{"-grid_cells", "32,4,1"},        {"-domain_length", "1,0.125,0.03125"},
                  {"-bc_xmin", "inflow"},           {"-bc_xmin_velocity", "0.1,0,0"},
                  {"-bc_xmax", "outflow"},          {"-bc_ymin", "slip"},
                  {"-bc_ymax", "slip"},             {"-bc_zmin", "periodic"},
                  {"-bc_zmax", "periodic"},         {"-gravity", "0,0,0"}};
  FluidOnGrid f;
  ASSERT_EQ(f.setup(PETSC_COMM_WORLD), 0);
  auto eps = [](const Vec3 &x) { return 1.0 - 0.45 * std::exp(-std::pow((x[0] - 0.1) / 0.12, 2)); };
  ASSERT_EQ(set_fraction(f, eps), 0);
  ASSERT_EQ(f.fluid.initialize(), 0);
  for (int n = 0; n < 50; ++n) {
    PetscReal dt;
    std::string reason;
    ASSERT_EQ(f.fluid.stable_step(&dt, &reason), 0);
    ASSERT_EQ(f.fluid.step(std::min<PetscReal>(dt, 0.02)), 0);
  }
  // eps_f u_f on every x face, against the inflow's superficial velocity U.
  const auto &g = f.grid;
  const double flux_in = 0.1;
  ASSERT_LT(eps(centre(g, {0, 0, 0})), 0.75);  // the bed touches the inflow
  View u;
  Box faces;
  talus::flow::owned_box(g.face_dm(0), &faces);
  DMDAVecGetArrayRead(g.face_dm(0), f.fluid.velocity()[0], &u.a);
  double worst = 0.0, interstitial_centre = 0.0;
  talus::flow::for_each(faces, [&](const Index &p) {
    const PetscInt i = p[0];
    const double eps_face = 0.5 * (eps(centre(g, {std::max<PetscInt>(i - 1, 0), 0, 0})) +
                                   eps(centre(g, {std::min<PetscInt>(i, 31), 0, 0})));
    worst = std::max(worst, std::abs(eps_face * u(p) - flux_in));
    if (i == 16) interstitial_centre = u(p) * eps_face / flux_in;
  });
  DMDAVecRestoreArrayRead(g.face_dm(0), f.fluid.velocity()[0], &u.a);
  worst = global_max(worst);
  interstitial_centre = global_max(interstitial_centre);
  PetscPrintf(PETSC_COMM_WORLD,
              "plug flow: largest |eps_f u_f - U| = %.2e of U (u eps / U at x = 0.5: %.12f)\n",
              worst / flux_in, interstitial_centre);
  EXPECT_LE(worst, 1e-9 * flux_in);
  EXPECT_LT(f.fluid.divergence_max(), 1e-8);
}

TEST(FlowPorous, TimeVaryingFractionContinuity) {
  ScopedOptions o{{"-grid_cells", "16,16,1"}, {"-domain_length", "1,1,0.0625"},
                  {"-bc_zmin", "periodic"},   {"-bc_zmax", "periodic"},
                  {"-bc_ymax", "outflow"},    {"-gravity", "0,0,0"}};
  FluidOnGrid f;
  ASSERT_EQ(f.setup(PETSC_COMM_WORLD), 0);
  const double period = 0.5, dt = 0.01;
  auto eps_at = [&](double t) {
    return [=](const Vec3 &x) {
      const double r2 = std::pow(x[0] - 0.5, 2) + std::pow(x[1] - 0.4, 2);
      return 1.0 - 0.3 * std::pow(std::sin(PETSC_PI * t / period), 2) * std::exp(-r2 / 0.0225);
    };
  };
  ASSERT_EQ(set_fraction(f, eps_at(0.0)), 0);
  ASSERT_EQ(f.fluid.initialize(), 0);
  const auto &g = f.grid;
  double worst = 0.0, rate_max = 0.0;
  for (int n = 0; n < 20; ++n) {
    const auto eps_old = eps_at(n * dt), eps_new = eps_at((n + 1) * dt);
    ASSERT_EQ(set_fraction(f, eps_new), 0);
    ASSERT_EQ(f.fluid.step(dt), 0);
    // div(eps u) + (eps^{n+1} - eps^n) / dt, cell by cell, from the face velocities.
    talus::grid::Velocity local{};
    std::array<View, 3> u;
    for (int c = 0; c < 3; ++c) DMCreateLocalVector(g.face_dm(c), &local[c]);
    ASSERT_EQ(g.velocity_to_local(f.fluid.velocity(), local), 0);
    for (int c = 0; c < 2; ++c) DMDAVecGetArrayRead(g.face_dm(c), local[c], &u[c].a);
    Box cells;
    talus::flow::owned_box(g.cell_dm(), &cells);
    talus::flow::for_each(cells, [&](const Index &q) {
      double residual = (eps_new(centre(g, q)) - eps_old(centre(g, q))) / dt;
      rate_max = std::max(rate_max, std::abs(residual));
      for (int d = 0; d < 2; ++d) {
        // eps on the face: mean of the two cells, the cell itself outside the box.
        auto eps_face = [&](const Index &p) {
          Index m = talus::flow::shifted(p, d, -1), r = p;
          m[d] = std::max<PetscInt>(m[d], 0);
          r[d] = std::min<PetscInt>(r[d], g.cells()[d] - 1);
          return 0.5 * (eps_new(centre(g, m)) + eps_new(centre(g, r)));
        };
        const Index up = talus::flow::shifted(q, d, 1);
        residual += (eps_face(up) * u[d](up) - eps_face(q) * u[d](q)) / g.spacing()[d];
      }
      worst = std::max(worst, std::abs(residual));
    });
    for (int c = 0; c < 2; ++c) DMDAVecRestoreArrayRead(g.face_dm(c), local[c], &u[c].a);
    for (int c = 0; c < 3; ++c) VecDestroy(&local[c]);
  }
  worst = global_max(worst);
  rate_max = global_max(rate_max);
  PetscPrintf(PETSC_COMM_WORLD,
              "eps(t): largest |div(eps u) + d(eps)/dt| = %.2e of max |d(eps)/dt| = %.3g 1/s\n",
              worst / rate_max, rate_max);
  EXPECT_GT(rate_max, 1.0);
  EXPECT_LE(worst, 1e-7 * rate_max);
}

namespace {

// `steps` steps of dt against fixed particles (zero velocity) of drag coefficient field
// `coefficient` (cells): each step the coupling hands the fluid S = -K u^n (the reaction to the
// drag K u^n it computed on the particles from the cell velocity; -coupling_fluid_drag implicit
// hands the same for fixed particles, its lumping term) and, unless `explicit_only`, K.
void steps_against_fixed_particles(talus::flow::Fluid &fluid, Vec coefficient, PetscReal dt,
                                   int steps, bool explicit_only) {
  Vec source, cell_velocity, k;
  DMCreateGlobalVector(fluid.vector_dm(), &source);
  DMCreateGlobalVector(fluid.vector_dm(), &cell_velocity);
  VecDuplicate(cell_velocity, &k);  // K in each component
  for (int c = 0; c < 3; ++c) VecStrideScatter(coefficient, c, k, INSERT_VALUES);
  for (int n = 0; n < steps; ++n) {
    EXPECT_EQ(fluid.cell_velocity(cell_velocity), 0);
    VecPointwiseMult(source, k, cell_velocity);
    VecScale(source, -1.0);
    EXPECT_EQ(fluid.set_momentum_exchange(source, explicit_only ? nullptr : coefficient), 0);
    EXPECT_EQ(fluid.step(dt), 0);
  }
  VecDestroy(&k);
  VecDestroy(&source);
  VecDestroy(&cell_velocity);
}

// The same with a uniform K.
void steps_against_fixed_particles(talus::flow::Fluid &fluid, PetscReal K, PetscReal dt,
                                   int steps, bool explicit_only) {
  Vec coefficient;
  DMCreateGlobalVector(fluid.grid().cell_dm(), &coefficient);
  VecSet(coefficient, K);
  steps_against_fixed_particles(fluid, coefficient, dt, steps, explicit_only);
  VecDestroy(&coefficient);
}

// A uniform body force g_x against fixed particles of drag coefficient K (above). Returns the
// largest |u_x| after `steps` steps.
double body_force_against_drag(PetscReal K, PetscReal dt, int steps, bool explicit_only) {
  FluidOnGrid f;
  EXPECT_EQ(f.setup(PETSC_COMM_WORLD), 0);
  EXPECT_EQ(set_fraction(f, [](const Vec3 &) { return 0.5; }), 0);
  EXPECT_EQ(f.fluid.initialize(), 0);
  steps_against_fixed_particles(f.fluid, K, dt, steps, explicit_only);
  PetscReal speed;
  VecNorm(f.fluid.velocity()[0], NORM_INFINITY, &speed);
  PetscReal lowest;
  VecMin(f.fluid.velocity()[0], nullptr, &lowest);
  if (!explicit_only) {
    EXPECT_NEAR(lowest, speed, 1e-12 * speed);  // uniform
  }
  return speed;
}

}  // namespace

TEST(FlowPorous, StiffDragSteadyVelocity) {
  ScopedOptions o{{"-grid_cells", "8,8,1"},  {"-domain_length", "1,1,0.125"},
                  {"-bc_xmin", "periodic"},  {"-bc_xmax", "periodic"},
                  {"-bc_ymin", "periodic"},  {"-bc_ymax", "periodic"},
                  {"-bc_zmin", "periodic"},  {"-bc_zmax", "periodic"},
                  {"-gravity", "1,0,0"},     {"-fluid_rho", "1000"}};
  const PetscReal rho = 1000, eps = 0.5, g = 1, dt = 1e-3;
  const PetscReal K = 1e4 * rho / dt;  // K dt / rho = 1e4, K dt / (eps rho) = 2e4
  const double expected = eps * rho * g / K;
  for (const char *viscous : {"explicit", "implicit"}) {
    ScopedOptions v{{"-flow_viscous", viscous}};
    const double implicit = body_force_against_drag(K, dt, 10, false);
    PetscPrintf(PETSC_COMM_WORLD,
                "stiff drag (%s viscosity): u = %.15e, eps rho g / K = %.15e (rel. %.1e)\n",
                viscous, implicit, expected, std::abs(implicit - expected) / expected);
    EXPECT_NEAR(implicit, expected, 1e-12 * expected) << viscous;
  }
  const double explicit_speed = body_force_against_drag(K, dt, 4, true);
  PetscPrintf(PETSC_COMM_WORLD, "explicit exchange after 4 steps: |u| = %.2e m/s\n",
              explicit_speed);
  EXPECT_GT(explicit_speed, 1e6 * expected);
}

namespace {

// The pressure of every cell in natural order (x fastest), on every rank.
std::vector<double> natural_pressure(const talus::flow::Fluid &fluid) {
  DM cell = fluid.grid().cell_dm();
  Vec natural, all;
  VecScatter to_all;
  DMDACreateNaturalVector(cell, &natural);
  DMDAGlobalToNaturalBegin(cell, fluid.pressure(), INSERT_VALUES, natural);
  DMDAGlobalToNaturalEnd(cell, fluid.pressure(), INSERT_VALUES, natural);
  VecScatterCreateToAll(natural, &to_all, &all);
  VecScatterBegin(to_all, natural, all, INSERT_VALUES, SCATTER_FORWARD);
  VecScatterEnd(to_all, natural, all, INSERT_VALUES, SCATTER_FORWARD);
  const PetscScalar *a;
  PetscInt n;
  VecGetSize(all, &n);
  VecGetArrayRead(all, &a);
  std::vector<double> p(a, a + n);
  VecRestoreArrayRead(all, &a);
  VecScatterDestroy(&to_all);
  VecDestroy(&all);
  VecDestroy(&natural);
  return p;
}

}  // namespace

// Plug flow of superficial velocity U through a fixed bed (eps = 0.5 up to the inflow, uniform
// K, S = -K u^n): the interstitial u = U / eps, and the pressure gradient is the drag,
// dphi/dx = -K u / eps, whatever K dt / (eps rho) (here 100): the projection carries K.
namespace {

void bed_pressure_gradient() {
  const PetscReal eps = 0.5, rho = 1000, dt = 0.01, U = 0.01;
  const PetscReal K = 100 * eps * rho / dt;
  FluidOnGrid f;
  EXPECT_EQ(f.setup(PETSC_COMM_WORLD), 0);
  EXPECT_EQ(set_fraction(f, [&](const Vec3 &) { return eps; }), 0);
  EXPECT_EQ(f.fluid.initialize(), 0);
  steps_against_fixed_particles(f.fluid, K, dt, 3, false);
  // The gradient between cells 4 and 11 (away from the inflow and outflow sides).
  const auto p = natural_pressure(f.fluid);
  const double p4 = p[4], p11 = p[11];
  const double gradient = (p11 - p4) / (7 * f.grid.spacing()[0]);
  const double expected = -K * (U / eps) / eps;
  PetscPrintf(PETSC_COMM_WORLD, "bed: dphi/dx = %.12g Pa/m, -K u / eps = %.12g (rel. %.1e)\n",
              gradient, expected, std::abs(gradient / expected - 1));
  EXPECT_NEAR(gradient, expected, 1e-9 * std::abs(expected));
}

}  // namespace

TEST(FlowPorous, BedPressureGradientIsTheDrag) {
  ScopedOptions o{{"-grid_cells", "16,4,1"},        {"-domain_length", "1,0.25,0.0625"},
                  {"-bc_xmin", "inflow"},           {"-bc_xmin_velocity", "0.01,0,0"},
                  {"-bc_xmax", "outflow"},          {"-bc_ymin", "slip"},
                  {"-bc_ymax", "slip"},             {"-bc_zmin", "periodic"},
                  {"-bc_zmax", "periodic"},         {"-gravity", "0,0,0"}};
  for (const char *viscous : {"explicit", "implicit"}) {
    ScopedOptions v{{"-flow_viscous", viscous}};
    bed_pressure_gradient();
  }
}

namespace {

// A bed at a porosity step (the fluidised bed's column, cases/verification/fluidised-bed, in
// x): clear liquid, seven cells of packing (eps_b = 0.383, Ergun's viscous coefficient
// K_b = 150 (1 - eps_b)^2 mu / (eps_b d^2) of 1 mm spheres), one cell 30 % filled (eps and K of
// that share of packing) and clear liquid again, superficial velocity U through it. Steady, the
// drag in each cell per unit fluid volume, K_c (U / eps_c) / eps_c, is carried by the pressure:
// the drop from the first to the last cell is exactly
//     sum_c h K_c U / eps_c^2,
// Ergun's gradient times the packing's height plus the top cell's share. Returns the drop over
// that, less 1.
double porous_step_drop_error() {
  const PetscReal mu = 1e-3, d = 1e-3, U = 2.4e-3, eps_b = 0.383, fill = 0.3, dt = 2e-4;
  const PetscReal K_b = 150 * (1 - eps_b) * (1 - eps_b) * mu / (eps_b * d * d);
  FluidOnGrid f;
  EXPECT_EQ(f.setup(PETSC_COMM_WORLD), 0);
  const auto &g = f.grid;
  const PetscReal h = g.spacing()[0];
  auto layer = [&](const Vec3 &x) { return static_cast<int>(std::floor(x[0] / h)); };
  auto eps = [&](const Vec3 &x) {
    const int i = layer(x);
    return i >= 2 && i <= 8 ? eps_b : i == 9 ? 1 - fill * (1 - eps_b) : 1.0;
  };
  auto drag = [&](const Vec3 &x) {
    const int i = layer(x);
    return i >= 2 && i <= 8 ? K_b : i == 9 ? fill * K_b : 0.0;
  };
  EXPECT_EQ(set_fraction(f, eps), 0);
  Vec K;
  DMCreateGlobalVector(g.cell_dm(), &K);
  EXPECT_EQ(f.fluid.set_cell_field(K, drag), 0);
  EXPECT_EQ(f.fluid.initialize(), 0);
  steps_against_fixed_particles(f.fluid, K, dt, 6, false);
  VecDestroy(&K);
  double expected = 0.0;
  for (PetscInt i = 0; i < g.cells()[0]; ++i) {
    const Vec3 x{g.cell_centre(0, i), 0, 0};
    expected += h * drag(x) * U / (eps(x) * eps(x));
  }
  const auto p = natural_pressure(f.fluid);
  const double drop = p[0] - p[g.cells()[0] - 1];
  PetscPrintf(PETSC_COMM_WORLD,
              "porous step: drop %.12g Pa, sum h K U / eps^2 = %.12g Pa (rel. %.2e)\n", drop,
              expected, drop / expected - 1);
  return drop / expected - 1;
}

}  // namespace

// The exchange at a porosity step (pressure.hpp, FaceCoefficients; Fluid::cell_velocity): the
// drop through a bed is its drag, to 1e-9 with explicit viscosity (the Poisson tolerance;
// inertia, rho u^2 / 2 through the step, is left out with rho = 1; measured 8e-14) and 1e-6 with
// implicit viscosity (measured 1.5e-7, 5e-6 Pa, the same after 6, 20 and 60 steps). Before, the
// face took mean(S) / mean(eps) and mean(K) / mean(eps) and the cell velocity the mean of its
// two faces: 31.03 Pa of 34.47, -10.0 % (3.45 Pa lost at the bed's two ends), with either
// viscous treatment.
TEST(FlowPorous, PorousStepDropIsTheBedsDrag) {
  ScopedOptions o{{"-grid_cells", "24,4,1"},        {"-domain_length", "0.048,0.008,0.002"},
                  {"-bc_xmin", "inflow"},           {"-bc_xmin_velocity", "2.4e-3,0,0"},
                  {"-bc_xmax", "outflow"},          {"-bc_ymin", "slip"},
                  {"-bc_ymax", "slip"},             {"-bc_zmin", "periodic"},
                  {"-bc_zmax", "periodic"},         {"-gravity", "0,0,0"},
                  {"-fluid_rho", "1"},              {"-fluid_mu", "1e-3"}};
  for (const char *viscous : {"explicit", "implicit"}) {
    ScopedOptions v{{"-flow_viscous", viscous}};
    const double tolerance = std::string(viscous) == "explicit" ? 1e-9 : 1e-6;
    EXPECT_NEAR(porous_step_drop_error(), 0.0, tolerance) << viscous;
  }
}

namespace {

// One step of a periodic flow with uniform eps and non-uniform S and K; `tolerance` relative.
void momentum_balance_one_step(double tolerance) {
  const PetscReal rho = 1000, eps = 0.7, dt = 1e-3;
  FluidOnGrid f;
  EXPECT_EQ(f.setup(PETSC_COMM_WORLD), 0);
  const auto &g = f.grid;
  EXPECT_EQ(set_fraction(f, [&](const Vec3 &) { return eps; }), 0);
  // Exactly divergence-free on the grid: each component is independent of its own coordinate.
  EXPECT_EQ(f.fluid.set_velocity([](int c, const Vec3 &x) {
    if (c == 0) return 0.1 * std::sin(two_pi * x[1]) * std::cos(two_pi * x[2]);
    if (c == 1) return 0.05 * std::cos(two_pi * x[0]) * std::sin(two_pi * x[2]);
    return 0.02 * std::sin(two_pi * x[0]) * std::sin(two_pi * x[1]);
  }),
            0);
  EXPECT_EQ(f.fluid.initialize(), 0);
  auto source = [](int c, const Vec3 &x) {
    return 50.0 * (c + 1) * std::sin(two_pi * (x[0] + 0.3 * c)) * std::cos(two_pi * x[1]) + 20.0;
  };
  auto drag = [](const Vec3 &x) {
    return 2e3 * (1.0 + 0.5 * std::sin(two_pi * x[0]) * std::cos(two_pi * x[2]));
  };
  Vec S, K;
  DMCreateGlobalVector(f.fluid.vector_dm(), &S);
  DMCreateGlobalVector(g.cell_dm(), &K);
  EXPECT_EQ(f.fluid.set_cell_field(K, drag), 0);
  {
    PetscScalar ****s;
    Box cells;
    talus::flow::owned_box(g.cell_dm(), &cells);
    DMDAVecGetArrayDOF(f.fluid.vector_dm(), S, &s);
    talus::flow::for_each(cells, [&](const Index &q) {
      for (int c = 0; c < 3; ++c) s[q[2]][q[1]][q[0]][c] = source(c, centre(g, q));
    });
    DMDAVecRestoreArrayDOF(f.fluid.vector_dm(), S, &s);
  }
  EXPECT_EQ(f.fluid.set_momentum_exchange(S, K), 0);
  std::array<Vec, 3> before;
  for (int c = 0; c < 3; ++c) {
    VecDuplicate(f.fluid.velocity()[c], &before[c]);
    VecCopy(f.fluid.velocity()[c], before[c]);
  }
  EXPECT_EQ(f.fluid.step(dt), 0);
  const double volume = g.cell_volume();
  for (int c = 0; c < 3; ++c) {
    View u_old, u_new;
    Box faces;
    talus::flow::owned_box(g.face_dm(c), &faces);
    DMDAVecGetArrayRead(g.face_dm(c), before[c], &u_old.a);
    DMDAVecGetArrayRead(g.face_dm(c), f.fluid.velocity()[c], &u_new.a);
    double change = 0.0, given = 0.0, scale = 0.0;
    talus::flow::for_each(faces, [&](const Index &p) {
      const Vec3 a = centre(g, talus::flow::shifted(p, c, -1)), b = centre(g, p);
      const double S_f = 0.5 * (source(c, a) + source(c, b)), K_f = 0.5 * (drag(a) + drag(b));
      change += eps * rho * (u_new(p) - u_old(p)) * volume;
      const double exchange = S_f + K_f * (u_old(p) - u_new(p));
      given += dt * exchange * volume;
      scale += dt * (std::abs(S_f) + std::abs(K_f * (u_old(p) - u_new(p)))) * volume;
    });
    DMDAVecRestoreArrayRead(g.face_dm(c), f.fluid.velocity()[c], &u_new.a);
    DMDAVecRestoreArrayRead(g.face_dm(c), before[c], &u_old.a);
    change = global_sum(change);
    given = global_sum(given);
    scale = global_sum(scale);
    PetscPrintf(PETSC_COMM_WORLD,
                "component %d: fluid momentum change %.15e, exchange %.15e N s (rel. %.1e)\n", c,
                change, given, std::abs(change - given) / scale);
    EXPECT_NEAR(change, given, tolerance * scale) << "component " << c;
    VecDestroy(&before[c]);
  }
  VecDestroy(&S);
  VecDestroy(&K);
}

}  // namespace

TEST(FlowPorous, MomentumBalanceOneStep) {
  ScopedOptions o{{"-grid_cells", "6,5,4"},  {"-domain_length", "1,1,1"},
                  {"-bc_xmin", "periodic"},  {"-bc_xmax", "periodic"},
                  {"-bc_ymin", "periodic"},  {"-bc_ymax", "periodic"},
                  {"-bc_zmin", "periodic"},  {"-bc_zmax", "periodic"},
                  {"-gravity", "0,0,0"},     {"-fluid_rho", "1000"}};
  {
    ScopedOptions v{{"-flow_viscous", "explicit"}};
    momentum_balance_one_step(1e-12);
  }
  {  // the Crank-Nicolson solve leaves its residual (rtol 1e-12) in the balance: 2e-14 measured
    ScopedOptions v{{"-flow_viscous", "implicit"}};
    momentum_balance_one_step(1e-11);
  }
}

TEST(FlowPorous, FractionOutsideUnitIntervalIsRefused) {
  ScopedOptions o{{"-grid_cells", "8,8,1"}, {"-bc_zmin", "periodic"}, {"-bc_zmax", "periodic"}};
  FluidOnGrid f;
  ASSERT_EQ(f.setup(PETSC_COMM_WORLD), 0);
  for (double bad : {0.0, -0.1, 1.2}) {
    const PetscErrorCode ierr = talus::test::quietly([&] {
      return set_fraction(f, [&](const Vec3 &x) { return x[0] > 0.7 && x[1] < 0.2 ? bad : 0.5; });
    });
    EXPECT_EQ(ierr, PETSC_ERR_USER_INPUT) << bad;
  }
}
