// Pressure Poisson benchmark (issue 2): cost of talus::flow::PressureSolver, the operator and
// KSP the flow solver uses, on n^3 cells of a closed unit box (walls on every side, so the
// constant null space is removed: the flow's hardest case), for each solver fragment
// options/solvers/pressure_<name>.opts, at constant density and with a density jump
// (heavy below z = 0.5, light above, as water under air).
//
// For every combination it prints one table row: CG iterations to the fragment's tolerance,
// set-up time (assembly + KSPSetUp, first build), re-setup time (the same after the density
// changed: what a moving free surface pays per step), solve time (best of -bench_repeats solves
// from a zero guess), the CPU time of set-up and solve (busiest rank), and the wall times of
// set-up and solve per unknown (us). The right-hand side is a fixed pseudo-random field (every
// wavelength present, mean removed by the solver); it is the same for every solver.
// Run it on 1 and 2 ranks with `cmake --build build --target benchmark_poisson`, or by hand:
//   OMP_NUM_THREADS=1 mpiexec -n 2 build/talus_poisson_benchmark
// Options:
//   -bench_sizes 32,64,128         cells per axis
//   -bench_solvers boomeramg,boomeramg_untruncated,mg   fragments options/solvers/pressure_<name>.opts
//   -bench_density_ratio 1000      heavy/light density of the jump case (1 = skip that case)
//   -bench_repeats 3               solves per combination (the fastest is reported)
// Any -pressure_* option on the command line is given to every run after the fragment, to try
// a setting, e.g. -pressure_pc_hypre_boomeramg_strong_threshold 0.25.
// Not run by ctest: it measures; the build keeps it compiling.
#include <petscksp.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "talus/core/options.hpp"
#include "talus/flow/pressure.hpp"
#include "talus/grid/grid.hpp"

namespace {

struct BenchOptions {
  std::vector<PetscInt> sizes{32, 64, 128};
  std::vector<std::string> solvers{"boomeramg", "boomeramg_untruncated", "mg"};
  PetscReal density_ratio = 1000.0;
  PetscInt repeats = 3;
  std::string extra; // the -pressure_* options of the command line
};

struct Result {
  PetscInt n = 0;
  std::string solver;
  PetscReal ratio = 1;
  PetscInt iterations = 0;
  double setup = 0, resetup = 0, solve = 0; // wall time (s)
  double setup_cpu = 0, solve_cpu = 0;      // CPU time of the busiest rank (s)
};

std::string solver_file(const std::string &name) {
  return std::string(TALUS_SOURCE_DIR) + "/options/solvers/pressure_" + name +
         ".opts";
}

std::vector<std::string> split(const std::string &list) {
  std::vector<std::string> items;
  std::stringstream s(list);
  for (std::string item; std::getline(s, item, ',');)
    if (!item.empty())
      items.push_back(item);
  return items;
}

PetscErrorCode read_options(MPI_Comm comm, BenchOptions *o) {
  std::vector<PetscReal> sizes(o->sizes.begin(), o->sizes.end());
  std::string solvers = "boomeramg,boomeramg_untruncated,mg";
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, "", "Poisson benchmark", "");
  PetscCall(talus::opt::real_vector(PetscOptionsObject, "-bench_sizes",
                                    "Cells per axis of each grid", sizes,
                                    &sizes, talus::opt::between(4, 4096)));
  PetscCall(talus::opt::string(
      PetscOptionsObject, "-bench_solvers",
      "Comma-separated solver fragments options/solvers/pressure_<name>.opts",
      solvers, &solvers));
  PetscCall(talus::opt::real(
      PetscOptionsObject, "-bench_density_ratio",
      "Heavy/light density of the jump case; 1 runs constant density only",
      o->density_ratio, &o->density_ratio, talus::opt::between(1, 1e6)));
  PetscCall(
      talus::opt::integer(PetscOptionsObject, "-bench_repeats",
                          "Solves per combination; the fastest is reported",
                          o->repeats, &o->repeats, 1, 100));
  PetscOptionsEnd();
  o->sizes.clear();
  for (PetscReal s : sizes) {
    PetscCheck(s == std::floor(s), comm, PETSC_ERR_USER_INPUT,
               "Option -bench_sizes: %g is not a whole number of cells",
               (double)s);
    o->sizes.push_back(static_cast<PetscInt>(s));
  }
  o->solvers = split(solvers);
  PetscCheck(!o->solvers.empty(), comm, PETSC_ERR_USER_INPUT,
             "Option -bench_solvers is empty; give names such as boomeramg,mg");
  for (const auto &s : o->solvers)
    PetscCheck(std::filesystem::exists(solver_file(s)), comm,
               PETSC_ERR_USER_INPUT,
               "Option -bench_solvers: no fragment %s for solver '%s'",
               solver_file(s).c_str(), s.c_str());
  PetscFunctionReturn(PETSC_SUCCESS);
}

// Moves the -pressure_* options of the command line into `extra`, so that each
// run's own options database gets them after its solver fragment.
PetscErrorCode take_solver_options(std::string *extra) {
  char *all;
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsGetAll(nullptr, &all));
  std::stringstream tokens(all);
  PetscCall(PetscFree(all));
  // PETSc's rule: a token starting with '-' and then a non-digit is an option
  // name.
  auto is_name = [](const std::string &t) {
    return t.size() > 1 && t[0] == '-' &&
           !std::isdigit(static_cast<unsigned char>(t[1])) && t[1] != '.';
  };
  std::vector<std::string> names;
  bool taking = false;
  for (std::string t; tokens >> t;) {
    if (is_name(t)) {
      taking = t.rfind("-pressure_", 0) == 0;
      if (taking)
        names.push_back(t);
    }
    if (taking)
      *extra += (extra->empty() ? "" : " ") + t;
  }
  for (const auto &name : names)
    PetscCall(PetscOptionsClearValue(nullptr, name.c_str()));
  PetscFunctionReturn(PETSC_SUCCESS);
}

// Heavy fluid (ratio) below the middle height, light (1) above.
PetscErrorCode set_density(const talus::grid::Grid &grid, PetscReal ratio,
                           Vec rho) {
  PetscInt xs, ys, zs, xm, ym, zm;
  PetscScalar ***r;
  PetscFunctionBeginUser;
  PetscCall(DMDAGetCorners(grid.cell_dm(), &xs, &ys, &zs, &xm, &ym, &zm));
  PetscCall(DMDAVecGetArray(grid.cell_dm(), rho, &r));
  const PetscReal middle = grid.origin()[2] + 0.5 * grid.length()[2];
  for (PetscInt k = zs; k < zs + zm; ++k)
    for (PetscInt j = ys; j < ys + ym; ++j)
      for (PetscInt i = xs; i < xs + xm; ++i)
        r[k][j][i] = grid.cell_centre(2, k) < middle ? ratio : 1.0;
  PetscCall(DMDAVecRestoreArray(grid.cell_dm(), rho, &r));
  PetscFunctionReturn(PETSC_SUCCESS);
}

double now(MPI_Comm comm) {
  MPI_Barrier(comm);
  return MPI_Wtime();
}

// CPU seconds of this process. On a machine shared with other jobs wall times
// vary with the load; CPU time stays close to the work done (it counts MPI
// busy-waiting too, so on several ranks it is an upper bound).
double cpu_seconds() {
  return static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
}

double max_over_ranks(MPI_Comm comm, double value) {
  double result = value;
  MPI_Allreduce(&value, &result, 1, MPI_DOUBLE, MPI_MAX, comm);
  return result;
}

// One grid size, solver and density, in an options database of its own so that
// the fragments of different solvers never mix.
PetscErrorCode run_one(MPI_Comm comm, const BenchOptions &o, PetscInt n,
                       const std::string &solver, PetscReal ratio,
                       Result *result) {
  PetscOptions db;
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsCreate(&db));
  const std::string cells =
      std::to_string(n) + "," + std::to_string(n) + "," + std::to_string(n);
  PetscCall(PetscOptionsSetValue(db, "-grid_cells", cells.c_str()));
  PetscCall(PetscOptionsSetValue(db, "-domain_length", "1,1,1"));
  PetscCall(PetscOptionsInsertFile(comm, db, solver_file(solver).c_str(),
                                   PETSC_TRUE));
  if (!o.extra.empty())
    PetscCall(PetscOptionsInsertString(db, o.extra.c_str()));
  PetscCall(PetscOptionsPush(db));
  {
    talus::grid::Grid grid;
    talus::flow::PressureSolver pressure;
    Vec rho, eps, b, phi;
    PetscRandom random;
    PetscCall(grid.setup(comm));
    PetscCall(pressure.setup(grid));
    PetscCall(DMCreateGlobalVector(grid.cell_dm(), &rho));
    PetscCall(VecDuplicate(rho, &b));
    PetscCall(VecDuplicate(rho, &phi));
    PetscCall(VecDuplicate(rho, &eps));
    PetscCall(VecSet(eps, 1.0));
    PetscCall(PetscRandomCreate(comm, &random));
    PetscCall(PetscRandomSetSeed(random, 20261213));
    PetscCall(PetscRandomSeed(random));
    PetscCall(VecSetRandom(b, random));
    PetscCall(PetscRandomDestroy(&random));
    PetscCall(VecShift(b, -0.5));

    PetscCall(set_density(grid, ratio, rho));
    double t0 = now(comm), c0 = cpu_seconds();
    PetscCall(pressure.update({rho, eps}));
    result->setup_cpu = max_over_ranks(comm, cpu_seconds() - c0);
    result->setup = now(comm) - t0;
    // A changed density (same values, new state) rebuilds as a moving interface
    // would.
    PetscCall(set_density(grid, ratio, rho));
    t0 = now(comm);
    PetscCall(pressure.update({rho, eps}));
    result->resetup = now(comm) - t0;

    result->solve = result->solve_cpu = 1e30;
    for (PetscInt r = 0; r < o.repeats; ++r) {
      PetscCall(VecSet(phi, 0.0));
      t0 = now(comm);
      c0 = cpu_seconds();
      PetscCall(pressure.solve(b, phi, r));
      result->solve_cpu =
          std::min(result->solve_cpu, max_over_ranks(comm, cpu_seconds() - c0));
      result->solve = std::min(result->solve, now(comm) - t0);
    }
    result->iterations = pressure.iterations();
    PetscCall(VecDestroy(&phi));
    PetscCall(VecDestroy(&b));
    PetscCall(VecDestroy(&rho));
    PetscCall(VecDestroy(&eps));
  }
  PetscCall(PetscOptionsPop());
  PetscCall(PetscOptionsDestroy(&db));
  result->n = n;
  result->solver = solver;
  result->ratio = ratio;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode run(MPI_Comm comm) {
  BenchOptions o;
  // Solver fragments name each other through ${TALUS_DIR}, as the cases do.
  setenv("TALUS_DIR", TALUS_SOURCE_DIR, 0);
  PetscMPIInt size;
  std::vector<Result> results;
  PetscFunctionBeginUser;
  PetscCall(take_solver_options(&o.extra));
  PetscCall(read_options(comm, &o));
  PetscCall(talus::opt::check_unused_options(comm));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  std::vector<PetscReal> ratios{1.0};
  if (o.density_ratio > 1.0)
    ratios.push_back(o.density_ratio);

  PetscCall(PetscPrintf(
      comm,
      "Poisson benchmark: %d rank(s), closed unit box (pure Neumann), "
      "talus::flow::PressureSolver, times in s, per unknown in us%s%s\n",
      size, o.extra.empty() ? "" : ", with ", o.extra.c_str()));
  PetscCall(PetscPrintf(
      comm, "%6s %10s %-22s %8s %4s %8s %8s %8s %8s %8s %9s %9s\n", "cells",
      "unknowns", "solver", "rho_jump", "its", "setup", "resetup", "solve",
      "cpu_set", "cpu_sol", "set/unk", "sol/unk"));
  for (PetscInt n : o.sizes)
    for (PetscReal ratio : ratios)
      for (const auto &solver : o.solvers) {
        Result r;
        PetscCall(run_one(comm, o, n, solver, ratio, &r));
        const double unknowns = double(n) * n * n;
        PetscCall(PetscPrintf(
            comm,
            "%4" PetscInt_FMT "^3 %10.0f %-22s %8.0f %4" PetscInt_FMT
            " %8.3f %8.3f %8.3f %8.3f %8.3f %9.3f %9.3f\n",
            n, unknowns, solver.c_str(), (double)ratio, r.iterations, r.setup,
            r.resetup, r.solve, r.setup_cpu, r.solve_cpu,
            1e6 * r.setup / unknowns, 1e6 * r.solve / unknowns));
        results.push_back(r);
      }

  // Iteration growth from the smallest to the largest grid (target: at
  // most 1.5x).
  const PetscInt small = *std::min_element(o.sizes.begin(), o.sizes.end());
  const PetscInt large = *std::max_element(o.sizes.begin(), o.sizes.end());
  for (const auto &solver : o.solvers)
    for (PetscReal ratio : ratios) {
      PetscInt its_small = 0, its_large = 0;
      for (const auto &r : results)
        if (r.solver == solver && r.ratio == ratio) {
          if (r.n == small)
            its_small = r.iterations;
          if (r.n == large)
            its_large = r.iterations;
        }
      if (small != large && its_small > 0)
        PetscCall(
            PetscPrintf(comm,
                        "iteration growth %s rho_jump=%.0f: %" PetscInt_FMT
                        "^3 -> %" PetscInt_FMT "^3: %" PetscInt_FMT
                        " -> %" PetscInt_FMT " = %.2fx\n",
                        solver.c_str(), (double)ratio, small, large, its_small,
                        its_large, double(its_large) / its_small));
    }
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace

int main(int argc, char **argv) {
  PetscCall(PetscInitialize(&argc, &argv, nullptr,
                            "Pressure Poisson benchmark: see "
                            "tests/benchmarks/poisson_benchmark.cpp"));
  PetscCall(run(PETSC_COMM_WORLD));
  PetscCall(PetscFinalize());
  return 0;
}
