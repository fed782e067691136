// Scene `pour`: bodies poured into a closed box and left to settle, the scene of the LIGGGHTS
// peer benchmark ../shared/peers/liggghts/in.settle: a box of base L x L and height H made of
// six plane walls, N bodies inserted at random without overlap and at rest into
// [-L/2 + a, L/2 - a]^2 x [a, H - 2a] (a = largest bounding radius, whole bodies inside: for
// spheres of radius r this is in.settle's region -L/2+r..L/2-r, r..0.49 with all_in), then
// gravity. Sizes, shapes and further batches or a feed come from the insertion options
// (include/talus/dem/insertion.hpp), materials and contact models from the DEM options
// (include/talus/dem/system.hpp); the walls are of -pour_wall_material. Walls of -dem_walls
// (dem/walls.hpp: a moving piston, a rotating cylinder) are added to the box's; the initial
// bodies are not kept clear of them.
//
// Options: -pour_count N, -pour_width L (m), -pour_height H (m), -pour_material NAME,
//          -pour_wall_material NAME, -pour_settle_time t (s): the timing is split there into
//          the pour+settle phase and the settled-bed phase, like the peer's two runs;
//          -pour_periodic_x: periodic in x instead of the two x walls.
// Bulk packing fraction, as in.settle measures it: the volume of the bodies whose centre lies
// in the core box 2 d from the side walls, 2 d above the floor and 3 d below the highest centre
// (d = largest size class; 20, 20 and 30 mm in in.settle), over the core's volume (NaN when the
// bed is too thin to have a core); and the bed fraction, all bodies over L^2 (z_max + d/2).
// Output: pour.csv in -output_dir, one row: count, width, zmax, n_core, phi_core, phi_bed,
// spheres, steps, seconds, sphere_steps_per_s, settle_steps, settle_seconds,
// settled_sphere_steps_per_s, neighbor_builds (neighbour-list builds, most of any rank; in
// parallel runs each follows a halo rebuild),
// ranks, ghost_spheres (all ranks, at the end), bytes_per_step (sent to other ranks by all
// ranks, mean over the run), pairs_per_sphere and contacts_per_sphere (sphere-sphere pairs of
// the neighbour lists and touching ones, at the end, over the spheres: the neighbour-search
// cost the benchmark compares between mono- and polydisperse pours), cpu_seconds_max and
// cpu_seconds_mean (CPU time of the steps per rank, slowest and mean: well below `seconds`
// when the machine is loaded), messages_per_step (all ranks) and reductions_per_step (per
// rank), whole driver steps; seconds: wall time of the steps, slowest rank, insertion excluded;
// and a line "RESULT ..." on stdout. Snapshots: spheres.xmf and bodies.xmf
// (include/talus/dem/output.hpp).
// Parallel runs (mpiexec -n N talus -options_file cases/pour/pour.opts): the box is split
// among ranks by a DMDA of cells (-dem_decomposition_cell_size, include/talus/parallel/
// decomposition.hpp), optionally balanced along an axis after the insertion
// (-dem_balance_axis, -dem_balance_sphere_cost, balance.hpp); a body belongs to the rank whose
// box holds its centre; the DEM step migrates, keeps a halo and sums ghost forces home
// (dem_exchange.hpp). -pour_periodic_x makes x periodic (no x walls; bodies wrap, ghost images
// shifted by L, also on one rank). Insertion: every rank draws the same bodies and keeps those
// it owns. Snapshots, CSV files and checkpoints are collective. The time series adds the
// total momentum; the progress line adds ghosts and neighbour-list builds.
// Checkpoint: the DEM state (parallel/dem_checkpoint.hpp: the particles with their contact
// history, the insertion's random state and counters, the removal counters and transport
// interval, so transport.csv continues); written right after a halo rebuild so that a restart on
// the same rank count continues bit for bit.
// Case: cases/pour/pour.opts. Tests: tests/cases/pour.cmake with tests/verification/pour_check.cpp;
// parallel: tests/cases/parallel.cmake with tests/verification/parallel_pour_check.cpp.
// Benchmark: tests/benchmarks/pour_benchmark.py, tests/benchmarks/parallel_pour_benchmark.py.
#include <petscviewerhdf5.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>

#include <sys/resource.h>

#include "talus/core/options.hpp"
#include "talus/dem/insertion.hpp"
#include "talus/dem/output.hpp"
#include "talus/dem/removal.hpp"
#include "talus/dem/system.hpp"
#include "talus/io/csv.hpp"
#include "talus/parallel/balance.hpp"
#include "talus/parallel/dem_exchange.hpp"
#include "talus/parallel/dem_checkpoint.hpp"
#include "talus/scene/dem_step_limit.hpp"
#include "talus/scene/scene.hpp"

namespace talus::scene {

namespace {

using dem::Box;
using dem::Vec3;

class PourScene final : public Scene {
 public:
  PetscErrorCode setup(const RunContext &ctx) override {
    std::string material, wall_material;
    PetscFunctionBeginUser;
    ctx_ = ctx;
    PetscCall(dem_.setup_from_options(ctx.comm));
    const auto names = dem_.materials().names();
    material = wall_material = names.front();
    PetscOptionsBegin(ctx.comm, "", "Pour scene", "");
    PetscCall(opt::integer(PetscOptionsObject, "-pour_count", "Bodies poured into the box",
                           count_, &count_, 1));
    PetscCall(opt::real(PetscOptionsObject, "-pour_width", "Box base L x L (m)", width_, &width_,
                        opt::Positive));
    PetscCall(opt::real(PetscOptionsObject, "-pour_height", "Box height H (m)", height_, &height_,
                        opt::Positive));
    PetscCall(opt::choice(PetscOptionsObject, "-pour_material", "Material of the bodies", names,
                          material, &material));
    PetscCall(opt::choice(PetscOptionsObject, "-pour_wall_material", "Material of the box walls",
                          names, wall_material, &wall_material));
    PetscCall(opt::real(PetscOptionsObject, "-pour_settle_time",
                        "Time splitting the timing into pour+settle and settled-bed phases (s)",
                        settle_time_, &settle_time_, opt::NonNegative));
    PetscCall(opt::boolean(PetscOptionsObject, "-pour_periodic_x",
                           "Periodic in x instead of the two x walls", periodic_x_, &periodic_x_));
    PetscOptionsEnd();
    // Walls of -dem_walls (a piston, a rotating drum) come first, then the box's.
    const int body_material = dem_.materials().index(material);
    const int wall = dem_.materials().index(wall_material);
    const PetscReal h = 0.5 * width_;
    auto &walls = dem_.walls();
    if (!periodic_x_) {
      walls.push_back(dem::make_plane_wall("x_low", wall, Vec3(-h, 0, 0), Vec3::UnitX()));
      walls.push_back(dem::make_plane_wall("x_high", wall, Vec3(h, 0, 0), -Vec3::UnitX()));
    }
    walls.push_back(dem::make_plane_wall("y_low", wall, Vec3(0, -h, 0), Vec3::UnitY()));
    walls.push_back(dem::make_plane_wall("y_high", wall, Vec3(0, h, 0), -Vec3::UnitY()));
    walls.push_back(dem::make_plane_wall("floor", wall, Vec3(0, 0, 0), Vec3::UnitZ()));
    walls.push_back(dem::make_plane_wall("lid", wall, Vec3(0, 0, height_), -Vec3::UnitZ()));
    domain_ = Box{Vec3(-h, -h, 0), Vec3(h, h, height_)};
    // Gravity is along -z and the bed settles on the floor: a split along z would end with
    // every body on the bottom ranks, so by default the box is split across x and y only.
    PetscCall(decomposition_.setup_box(ctx.comm, domain_.lo, domain_.hi - domain_.lo,
                                       {(bool)periodic_x_, false, false}, {}, {0, 0, 0}, {0, 0, 1}));
    const auto procs = decomposition_.procs();
    PetscCall(PetscPrintf(ctx.comm, "DEM decomposition: %" PetscInt_FMT " x %" PetscInt_FMT " x %" PetscInt_FMT
                          " ranks over %" PetscInt_FMT " x %" PetscInt_FMT " x %" PetscInt_FMT " cells\n",
                          procs[0], procs[1], procs[2], decomposition_.cells()[0],
                          decomposition_.cells()[1], decomposition_.cells()[2]));
    PetscCall(parallel::read_balance_options(ctx.comm, &balance_));
    PetscCall(exchange_.setup(decomposition_));
    PetscMPIInt rank;
    PetscCallMPI(MPI_Comm_rank(ctx.comm, &rank));
    insertion_.set_owner([this, rank](const Vec3 &x) {
      return decomposition_.owner(decomposition_.wrap(x)) == rank;
    });

    auto &particles = dem_.particles();
    PetscCall(insertion_.setup(ctx.comm, &particles, body_material,
                               dem_.materials().material(body_material).density));
    insertion_.set_periodic({(bool)periodic_x_, false, false}, domain_);
    // Along a periodic x, bodies are anywhere between two halo rebuilds (they wrap at them).
    Box may_be = domain_;
    if (periodic_x_) may_be.lo.x() = -PETSC_MAX_REAL, may_be.hi.x() = PETSC_MAX_REAL;
    PetscCall(removal_.setup(ctx.comm, insertion_.sizes(), may_be, ctx.output_dir));
    const PetscReal a = insertion_.max_bounding_radius();
    const Box region{Vec3(-h + a, -h + a, a), Vec3(h - a, h - a, height_ - 2 * a)};
    PetscCheck(!region.empty(), ctx.comm, PETSC_ERR_USER_INPUT,
               "The pour box %g x %g x %g m is too small for bodies of bounding radius %g m; "
               "enlarge -pour_width or -pour_height.",
               (double)width_, (double)width_, (double)height_, (double)a);
    PetscInt placed;
    PetscCall(insertion_.insert(&particles, region, count_, Vec3::Zero(), &placed));
    PetscCheck(placed == count_, ctx.comm, PETSC_ERR_USER_INPUT,
               "Only %" PetscInt_FMT " of -pour_count %" PetscInt_FMT " bodies fit at random into "
               "the insertion region (%g x %g x %g m); lower -pour_count, enlarge the box, or "
               "raise -dem_insert_max_attempts.",
               placed, count_, (double)(region.hi - region.lo).x(),
               (double)(region.hi - region.lo).y(), (double)(region.hi - region.lo).z());
    PetscCall(parallel::rebalance(decomposition_, particles, balance_));
    PetscCall(parallel::initial_rebuild(dem_, exchange_, 0));
    // One rank and a closed box: no body can migrate and no ghost exists, so the DEM system's
    // own one-rank step does the same work without the exchange's empty halo updates, reverse
    // sums and rebuild bounds (7-9 % of the instructions of a step, measured by callgrind).
    if (decomposition_.size() > 1 || periodic_x_) parallel::connect(dem_, exchange_);
    PetscCall(snapshots_.setup(ctx.comm, ctx.output_dir));
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  PetscErrorCode stable_step(StepLimit *limit) override { return dem_step_limit(dem_, limit); }

  PetscErrorCode step(PetscReal t, PetscReal dt) override {
    PetscFunctionBeginUser;
    count_messages();
    const double start = MPI_Wtime(), cpu_start = cpu_seconds();
    auto &particles = dem_.particles();
    bool rebalanced = false;
    PetscCall(parallel::rebalance_during_run(decomposition_, particles, balance_, steps_++, &rebalanced,
                                             split_pending_));
    split_pending_ = false;
    if (rebalanced) PetscCall(parallel::initial_rebuild(dem_, exchange_, steps_));
    // New or removed bodies need the ghosts out of the store; the changed layout makes the
    // next DEM step rebuild the halo on every rank.
    if (insertion_.due(t, dt)) particles.clear_ghosts();
    PetscCall(insertion_.step(&particles, t, dt));
    PetscCall(dem_.step(dt));
    if (any_in_outlet()) particles.clear_ghosts();
    PetscCall(removal_.step(&particles, t + dt));
    // Between insertions and removals the count changes only in migrations, which check it
    // themselves; debug builds check every step.
    const PetscInt changes = insertion_.inserted() + removal_.removed();
    if (changes != checked_changes_ || PetscDefined(USE_DEBUG)) {
      PetscCall(dem::check_body_count(ctx_.comm, particles, insertion_.inserted(),
                                      removal_.removed(), t + dt));
      checked_changes_ = changes;
    }
    const double seconds = MPI_Wtime() - start;
    cpu_seconds_ += cpu_seconds() - cpu_start;
    const PetscReal spheres = static_cast<PetscReal>(particles.owned_spheres());
    if (t + dt <= settle_time_ * (1 + 1e-12)) {
      pour_.add(spheres, seconds);
    } else {
      settled_.add(spheres, seconds);
    }
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  std::vector<std::string> series_columns() const override {
    return {"bodies",      "kinetic_energy", "sphere_contacts", "wall_contacts",
            "max_overlap", "momentum_x",     "momentum_y",      "momentum_z"};
  }
  PetscErrorCode series_values(std::vector<PetscReal> *values) override {
    PetscFunctionBeginUser;
    const auto &s = dem_.contact_stats();
    const dem::DemSystem::BodySums bodies = dem_.body_sums();
    PetscReal sum[7] = {(PetscReal)dem_.particles().owned_bodies(), bodies.kinetic_energy,
                        (PetscReal)s.sphere_contacts, (PetscReal)s.wall_contacts,
                        bodies.momentum.x(), bodies.momentum.y(), bodies.momentum.z()};
    PetscReal overlap = s.max_overlap;
    // Both reductions in flight at once: one wait per step.
    MPI_Request requests[2];
    PetscCallMPI(MPI_Iallreduce(MPI_IN_PLACE, sum, 7, MPIU_REAL, MPI_SUM, ctx_.comm, &requests[0]));
    PetscCallMPI(MPI_Iallreduce(MPI_IN_PLACE, &overlap, 1, MPIU_REAL, MPI_MAX, ctx_.comm, &requests[1]));
    PetscCallMPI(MPI_Waitall(2, requests, MPI_STATUSES_IGNORE));
    values->assign(sum, sum + 4);
    values->push_back(overlap);
    values->insert(values->end(), sum + 4, sum + 7);
    last_ke_ = sum[1];
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscErrorCode progress(std::string *line) override {
    char text[200];
    PetscFunctionBeginUser;
    PetscInt ghosts = exchange_.halo().stats().ghost_spheres;
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &ghosts, 1, MPIU_INT, MPI_SUM, ctx_.comm));
    std::snprintf(text, sizeof text,
                  "bodies %" PetscInt_FMT "  KE %.3e J  list builds %" PetscInt_FMT
                  "  ghost spheres %" PetscInt_FMT "  %.3g Msphere-steps/s",
                  insertion_.inserted() - removal_.removed(), (double)last_ke_,
                  dem_.neighbors().builds(), ghosts,
                  1e-6 * (pour_.rate() > 0 && settled_.steps == 0 ? pour_.rate() : settled_.rate()));
    *line = text;
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  PetscErrorCode write_snapshot(PetscInt index, PetscReal t) override {
    PetscFunctionBeginUser;
    PetscCall(snapshots_.write(index, t, dem_.particles()));
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  bool supports_checkpoint() const override { return true; }
  std::string checkpoint_signature() const override {
    char text[160];
    std::snprintf(text, sizeof text, "pour width=%.17g height=%.17g periodic_x=%d ",
                  (double)width_, (double)height_, (int)periodic_x_);
    return text + parallel::grading_signature(insertion_);
  }
  // Besides the DEM state: the step count and the ownership ranges along the balance axis
  // (re-balancing during the run changes them; a restart on the same rank count takes them
  // back before the bodies, so the bodies return to the ranks that saved them).
  PetscErrorCode save_checkpoint(PetscViewer hdf5) override {
    PetscFunctionBeginUser;
    PetscCall(parallel::save_dem(hdf5, dem_state(), {{static_cast<PetscReal>(steps_)}}));
    PetscCall(parallel::save_balance_ranges(hdf5, "/dem", decomposition_, balance_));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscErrorCode load_checkpoint(PetscViewer hdf5) override {
    std::vector<PetscReal> counters;
    std::vector<PetscInt> ranges;
    PetscFunctionBeginUser;
    PetscCall(parallel::load_balance_ranges(hdf5, "/dem", decomposition_, balance_, &ranges));
    if (!ranges.empty()) PetscCall(parallel::set_ranges(decomposition_, balance_.axis, ranges));
    // Another rank count (or a run saved without an axis): the first step balances anew.
    split_pending_ = ranges.empty() && balance_.axis >= 0;
    PetscCall(parallel::load_dem(hdf5, decomposition_, dem_state(), 1, &counters));
    steps_ = static_cast<PetscInt>(counters[0]);
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  PetscErrorCode finish(PetscReal t) override {
    PetscFunctionBeginUser;
    PetscCall(removal_.finish(t));
    PetscReal imbalance;
    PetscCall(parallel::work_imbalance(decomposition_, dem_.particles(), balance_.sphere_cost, &imbalance));
    PetscCall(PetscPrintf(ctx_.comm,
                          "DEM work imbalance at the end (max/mean over %d ranks, sphere cost %.3g "
                          "cells): %.3f\n",
                          (int)decomposition_.size(), (double)balance_.sphere_cost, (double)imbalance));
    const auto &b = dem_.particles().bodies();
    const PetscInt owned = dem_.particles().owned_bodies();
    const auto &d = insertion_.sizes().diameters;
    const PetscReal d_max = *std::max_element(d.begin(), d.end());
    const PetscReal density = dem_.materials().material(insertion_.body_material()).density;
    PetscReal zmax = PETSC_MIN_REAL;
    for (PetscInt i = 0; i < owned; ++i) zmax = std::max(zmax, b.position[i].z());
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &zmax, 1, MPIU_REAL, MPI_MAX, ctx_.comm));
    const PetscReal h = 0.5 * width_;
    const Box core{Vec3(-h + 2 * d_max, -h + 2 * d_max, 2 * d_max),
                   Vec3(h - 2 * d_max, h - 2 * d_max, zmax - 3 * d_max)};
    PetscReal sums[3] = {0, 0, 0};  // core count, core volume of bodies, all bodies' volume
    for (PetscInt i = 0; i < owned; ++i) {
      const PetscReal v = b.mass[i] / density;
      sums[2] += v;
      if (!core.contains(b.position[i])) continue;
      sums[0] += 1;
      sums[1] += v;
    }
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, sums, 3, MPIU_REAL, MPI_SUM, ctx_.comm));
    // A bed thinner than 5 d has no core (the 10:1 polydisperse benchmark pour: 47 mm of bed
    // under 30 mm grains): NaN, not a fraction of nothing that reads as a packing.
    const PetscReal phi_core =
        core.empty() ? std::numeric_limits<PetscReal>::quiet_NaN() : sums[1] / core.volume();
    const PetscReal phi_bed = sums[2] / (width_ * width_ * (zmax + 0.5 * d_max));
    // The slowest rank sets the pace.
    double seconds[2] = {pour_.seconds + settled_.seconds, settled_.seconds};
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, seconds, 2, MPI_DOUBLE, MPI_MAX, ctx_.comm));
    PetscReal spheres = static_cast<PetscReal>(dem_.particles().owned_spheres());
    PetscReal sphere_steps[2] = {pour_.sphere_steps + settled_.sphere_steps, settled_.sphere_steps};
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &spheres, 1, MPIU_REAL, MPI_SUM, ctx_.comm));
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, sphere_steps, 2, MPIU_REAL, MPI_SUM, ctx_.comm));
    const PetscReal steps = static_cast<PetscReal>(pour_.steps + settled_.steps);
    // Ghost spheres now and bytes every rank sent to others (halo, migration, reverse sums);
    // neighbour-list sphere pairs and touching sphere contacts now (each pair on one rank).
    PetscReal comm[4] = {(PetscReal)exchange_.halo().stats().ghost_spheres,
                         (PetscReal)exchange_.stats().bytes_sent,
                         (PetscReal)dem_.neighbors().first.size(),
                         (PetscReal)dem_.contact_stats().sphere_contacts};
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, comm, 4, MPIU_REAL, MPI_SUM, ctx_.comm));
    PetscReal builds = static_cast<PetscReal>(dem_.neighbors().builds());
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &builds, 1, MPIU_REAL, MPI_MAX, ctx_.comm));
    // CPU time of the steps per rank (MPI polling included): far below the wall time when the
    // machine is loaded and the ranks wait to be scheduled. Messages and reductions: PETSc's
    // counters (every MPI call of PETSc and Talus), over whole driver steps.
    PetscReal cpu[2] = {cpu_seconds_, cpu_seconds_}, counts[2] = {messages_, reductions_};
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &cpu[0], 1, MPIU_REAL, MPI_MAX, ctx_.comm));
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &cpu[1], 1, MPIU_REAL, MPI_SUM, ctx_.comm));
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &counts[0], 1, MPIU_REAL, MPI_SUM, ctx_.comm));
    cpu[1] /= decomposition_.size();
    const PetscReal counted = std::max<PetscReal>(1, static_cast<PetscReal>(counted_steps_));
    const PetscReal rate = seconds[0] > 0 ? sphere_steps[0] / seconds[0] : 0.0;
    const PetscReal settled_rate = seconds[1] > 0 ? sphere_steps[1] / seconds[1] : 0.0;
    PetscCall(io::write_csv(
        ctx_.comm, ctx_.output_dir + "/pour.csv",
        {"count", "width", "zmax", "n_core", "phi_core", "phi_bed", "spheres", "steps", "seconds",
         "sphere_steps_per_s", "settle_steps", "settle_seconds", "settled_sphere_steps_per_s",
         "neighbor_builds", "ranks", "ghost_spheres", "bytes_per_step", "pairs_per_sphere",
         "contacts_per_sphere", "cpu_seconds_max", "cpu_seconds_mean", "messages_per_step",
         "reductions_per_step"},
        {{(PetscReal)(insertion_.inserted() - removal_.removed())}, {width_}, {zmax}, {sums[0]},
         {phi_core}, {phi_bed}, {spheres}, {steps}, {seconds[0]}, {rate},
         {(PetscReal)settled_.steps}, {seconds[1]}, {settled_rate},
         {builds}, {(PetscReal)decomposition_.size()},
         {comm[0]}, {steps > 0 ? comm[1] / steps : 0.0}, {spheres > 0 ? comm[2] / spheres : 0.0},
         {spheres > 0 ? comm[3] / spheres : 0.0}, {cpu[0]}, {cpu[1]}, {counts[0] / counted},
         {counts[1] / counted}}));
    PetscCall(PetscPrintf(ctx_.comm,
                          "RESULT N=%" PetscInt_FMT " L=%g spheres=%g zmax=%.6g ncore=%g "
                          "phi_core=%.6g phi_bed=%.6g steps=%g seconds=%.4g "
                          "sphere-steps/s=%.4g settled-sphere-steps/s=%.4g\n",
                          insertion_.inserted() - removal_.removed(), (double)width_,
                          (double)spheres, (double)zmax, (double)sums[0], (double)phi_core,
                          (double)phi_bed, (double)steps, seconds[0], (double)rate,
                          (double)settled_rate));
    PetscFunctionReturn(PETSC_SUCCESS);
  }

 private:
  struct Timing {
    PetscInt steps = 0;
    PetscReal sphere_steps = 0.0;
    double seconds = 0.0;
    void add(PetscReal spheres, double s) { ++steps, sphere_steps += spheres, seconds += s; }
    double rate() const { return seconds > 0 ? sphere_steps / seconds : 0.0; }
  };

  static double cpu_seconds() {
    struct rusage u;
    getrusage(RUSAGE_SELF, &u);
    return u.ru_utime.tv_sec + 1e-6 * u.ru_utime.tv_usec + u.ru_stime.tv_sec + 1e-6 * u.ru_stime.tv_usec;
  }
  // Adds the messages and reductions of this rank since the previous step's start.
  void count_messages() {
    const PetscLogDouble sent = petsc_send_ct + petsc_isend_ct, reduced = petsc_allreduce_ct;
    if (counted_steps_ >= 0) messages_ += sent - last_sent_, reductions_ += reduced - last_reduced_;
    last_sent_ = sent, last_reduced_ = reduced;
    ++counted_steps_;
  }

  parallel::DemState dem_state() { return {dem_, exchange_, insertion_, removal_}; }
  // Whether an owned body is inside an outlet (the removal then needs the ghosts cleared).
  bool any_in_outlet() const {
    const auto &b = dem_.particles().bodies();
    for (const Box &o : removal_.outlets())
      for (PetscInt i = 0; i < dem_.particles().owned_bodies(); ++i)
        if (o.contains(b.position[i])) return true;
    return false;
  }

  RunContext ctx_;
  // Declared before the DEM system: its exchange hooks refer to these.
  parallel::Decomposition decomposition_;
  parallel::DemExchange exchange_;
  parallel::BalanceOptions balance_;
  bool split_pending_ = false;  // a restart's saved split did not apply (load_checkpoint)
  PetscBool periodic_x_ = PETSC_FALSE;
  dem::DemSystem dem_;
  dem::Insertion insertion_;
  dem::Removal removal_;
  Box domain_;
  PetscInt count_ = 10000;
  PetscReal width_ = 0.20, height_ = 0.50, settle_time_ = 0.6;
  Timing pour_, settled_;
  PetscReal last_ke_ = 0.0;
  PetscInt checked_changes_ = -1;
  double cpu_seconds_ = 0.0;
  PetscLogDouble messages_ = 0, reductions_ = 0, last_sent_ = 0, last_reduced_ = 0;
  PetscInt counted_steps_ = -1;  // steps whose whole loop the counters cover
  PetscInt steps_ = 0;  // steps taken (the re-balancing schedule), checkpointed
  dem::ParticleOutput snapshots_;
};

}  // namespace

std::unique_ptr<Scene> make_pour() { return std::make_unique<PourScene>(); }

}  // namespace talus::scene
