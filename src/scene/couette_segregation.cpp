// Scene `couette_segregation`: the bi-disperse bed sheared by a laminar Couette flow of the
// Couette paper (../shared/papers/004, Sec. 2.3; ../shared/CASES.md sec. 4): a box periodic in
// x with no-slip floor and side walls, grains of two sizes deposited by gravity into a bed, a
// lid moving at the speed of the grid's zmax wall (-bc_zmax_velocity) above the liquid. The
// fluid, the DEM and their unresolved coupling (drag law, fluid fraction, smoothing, DEM
// sub-steps) are those of CoupledBox (include/talus/scene/coupled_box.hpp), whose DEM walls on
// the non-periodic sides are the floor, the side walls and the lid moving with the fluid's lid.
//
// Phases.
//  1. Deposition (in setup, DEM alone; its time is not counted in t): -segregation_count
//     grains placed at random without overlap (dem::Insertion: sizes and mass fractions from
//     -dem_size_diameters / -dem_size_mass_fractions) in the box's plane up to
//     -segregation_insert_height (taller than the box: a dense random placement cannot reach
//     the bed's packing; grains above the grid top belong to the top ranks, decomposition.hpp),
//     then stepped at the DEM's safe step until their rms speed falls below
//     -segregation_settle_speed (checked every 100 steps once the free-fall time from the top
//     of the region has passed) or -segregation_deposit_time passes.
//     Gravity is reduced by buoyancy, g (1 - rho_f / rho_p), as in liquid at rest (there is no
//     drag in this phase: grains settle faster than in the liquid). The friction of the grains
//     may be set apart for this phase (-segregation_deposit_friction): it sets how densely
//     they pack, i.e. the bed height.
//     The DEM runs on the fluid grid's decomposition with a halo of its own for this phase; the
//     lid wall is taken out meanwhile. Every grain must end below the lid (else the run stops:
//     fewer grains or a taller box). The grid's even split of cells is not that of the bed's
//     work: with -dem_balance_axis the grid takes ranges that follow it at this hand-off
//     (CoupledBox, "Balance"; nothing of the liquid at rest is lost).
//  2. The bed is measured (bed_statistics.hpp): surface z_s (half the bulk packing fraction),
//     liquid height h_f = lid - z_s, Re = u_lid h_f / nu, Shields numbers of both sizes,
//     printed and written to segregation_summary.json; -segregation_tracked coarse grains are
//     chosen from the surface to half the bed; the lid wall is added for the grains.
//  3. The coupled run, t from 0 to -t_final (CoupledBox::step). Buoyancy (-coupling_buoyancy):
//     pressure_gradient (default), -V_p grad p of the computed pressure as the paper's eq. 1,
//     or archimedes, -rho_f V_p g of the liquid at rest.
//     Then: every -segregation_sample_interval the mean height
//     of each class (segregation.csv) and the tracked grains (tracked_grains.csv); from
//     -segregation_average_start on, the profiles are accumulated (bed_profile.csv at the end).
//
// Options: -segregation_count, -segregation_insert_height (m), -segregation_deposit_time (s),
//          -segregation_settle_speed (m/s), -segregation_deposit_friction,
//          -segregation_tracked, -segregation_sample_interval (s), -segregation_average_start (s), -segregation_profile_bins; and those of CoupledBox (-coupled_material...), the
//          grid, fluid, DEM, insertion and coupling parts.
// Outputs (in -output_dir): segregation_summary.json, segregation.csv (t, mean_height_fine,
//   mean_height_coarse, count_fine, count_coarse), tracked_grains.csv (t, grain, id, x
//   unwrapped, y, z, u_x, u_z), bed_profile.csv (z, phi, phi_fine, phi_coarse, u_x, after
//   deposition: phi_deposited); time-series columns mean_height_fine, mean_height_coarse and
//   the liquid's stream-wise balance lid_force_x, wall_force_x, exchange_force_x,
//   liquid_momentum_x (stream_wise_balance) after CoupledBox's; CoupledBox's snapshots.
//   Checkpoints (-checkpoint_interval, SIGTERM,
//   -restart): CoupledBox's state, the sample schedule, the deposition and bed numbers, the
//   deposited profile, the running profile sums (each rank's, and their total for a restart
//   on another rank count), the tracked grains and their unwrapping; a restart skips the
//   deposition and continues segregation.csv and tracked_grains.csv after the checkpoint's
//   time (rows the interrupted run wrote later are dropped: io::CsvWriter::resume). Test:
//   tests/cases/restart.cmake (couette). Plots:
//   tools/plot_segregation.py. Case: cases/couette-segregation/. Test:
//   tests/cases/segregation.cmake with tests/verification/segregation_check.cpp.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>

#include <petscviewerhdf5.h>

#include "talus/core/options.hpp"
#include "talus/diagnostics/bed_statistics.hpp"
#include "talus/flow/stencil.hpp"
#include "talus/io/checkpoint.hpp"
#include "talus/io/csv.hpp"
#include "talus/scene/coupled_box.hpp"
#include "talus/scene/dem_step_limit.hpp"

namespace talus::scene {

namespace {

using dem::Box;
using dem::Vec3;
namespace diag = talus::diagnostics;

// The paper's stated numbers (Sec. 2.3), printed next to ours.
constexpr PetscReal kPaperReynolds = 0.97, kPaperShields = 0.45;

class CouetteSegregation final : public CoupledBox {
 public:
  ~CouetteSegregation() override {
    VecDestroy(&previous_velocity_);
    VecDestroy(&velocity_);
  }
  bool supports_checkpoint() const override { return true; }
  std::string checkpoint_signature() const override {
    return CoupledBox::checkpoint_signature() + " couette grains=" + std::to_string(count_) +
           " tracked=" + std::to_string(tracked_count_) + " bins=" + std::to_string(bins_);
  }
  // Besides CoupledBox's state: the counters of case_counters() (the profile sums over all
  // ranks among them) and each rank's own profile sums (case_rank_words()).
  PetscErrorCode save_checkpoint(PetscViewer hdf5) override {
    PetscFunctionBeginUser;
    PetscCall(profiles_.global_sums(&checkpoint_profile_sums_));
    PetscCall(CoupledBox::save_checkpoint(hdf5));
    // The deposition's wall time (for the summary) apart from the state a restart reproduces.
    PetscCall(PetscViewerHDF5WriteAttribute(hdf5, "/dem", "deposition_seconds", PETSC_REAL, &deposit_seconds_));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  // Then the CSV files continue from the checkpoint's time.
  PetscErrorCode load_checkpoint(PetscViewer hdf5) override {
    PetscReal t;
    PetscFunctionBeginUser;
    PetscCall(CoupledBox::load_checkpoint(hdf5));
    PetscCall(create_balance_velocities());
    PetscCall(PetscViewerHDF5ReadAttribute(hdf5, "/dem", "deposition_seconds", PETSC_REAL, nullptr, &deposit_seconds_));
    PetscCall(io::checkpoint_time(hdf5, &t));
    PetscCall(open_series(t));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscErrorCode progress(std::string *line) override {
    char text[96];
    PetscFunctionBeginUser;
    PetscCall(CoupledBox::progress(line));
    std::snprintf(text, sizeof text, "  mean height fine %.3f mm coarse %.3f mm",
                  1e3 * (double)last_heights_[fine_], 1e3 * (double)last_heights_[coarse_]);
    *line += text;
    PetscFunctionReturn(PETSC_SUCCESS);
  }

 protected:
  // A new split of the grid (load balance): the balance's velocities on the new layout.
  PetscErrorCode repartition_case() override { return create_balance_velocities(); }
  PetscErrorCode setup_case() override {
    PetscFunctionBeginUser;
    PetscCall(read_options());
    PetscCall(check_size_classes());
    const Vec3 lo = origin(), l = length();
    PetscCall(profiles_.setup(ctx_.comm, lo.z(), lo.z() + l.z(), bins_, l.x() * l.y(), 2));
    checkpoint_profile_sums_.assign(profiles_.sum_words(), 0.0);
    // The liquid starts at rest: u^n of the first step's balance (stream_wise_balance).
    PetscCall(create_balance_velocities());
    // A restart takes the bed, its numbers and the samples from the checkpoint.
    if (ctx_.restarting) PetscFunctionReturn(PETSC_SUCCESS);
    PetscCall(deposit());
    PetscCall(measure_bed());
    PetscCall(open_series(-1));
    PetscCall(sample(0.0));
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  // segregation.csv and tracked_grains.csv: new, or (t_restart >= 0) continued after it.
  PetscErrorCode open_series(PetscReal t_restart) {
    const std::vector<std::string> columns{"t", "mean_height_fine", "mean_height_coarse",
                                           "count_fine", "count_coarse"};
    const std::string heights = ctx_.output_dir + "/segregation.csv";
    const std::string tracks = ctx_.output_dir + "/tracked_grains.csv";
    PetscFunctionBeginUser;
    if (t_restart < 0) {
      PetscCall(segregation_.open(ctx_.comm, heights, columns));
      PetscCall(tracks_.open(ctx_.comm, tracks, diag::TrackedGrains::columns()));
    } else {
      PetscCall(segregation_.resume(ctx_.comm, heights, columns, "t", t_restart));
      PetscCall(tracks_.resume(ctx_.comm, tracks, diag::TrackedGrains::columns(), "t", t_restart));
    }
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  // The state between samples, the same on every rank (rank 0's unwrapping of the tracks):
  // the sample schedule, the deposition and bed numbers of the summary, the last heights, the
  // deposited profile, the profile sums over all ranks (taken by save_checkpoint) and the
  // tracked grains. Sizes depend on the options only (the signature holds them).
  std::vector<PetscReal> case_counters() const override {
    std::vector<PetscReal> c{next_sample_,   deposit_t_,     (PetscReal)deposit_steps_,
                             deposit_rms_,   surface_,
                             bulk_phi_,      liquid_height_, reynolds_,
                             shear_stress_,  shields_fine_,  shields_coarse_,
                             last_heights_[0], last_heights_[1], (PetscReal)profiles_.samples()};
    std::vector<PetscReal> deposited = deposited_.phi;
    deposited.resize(bins_, 0.0);
    c.insert(c.end(), deposited.begin(), deposited.end());
    c.insert(c.end(), checkpoint_profile_sums_.begin(), checkpoint_profile_sums_.end());
    const std::vector<PetscReal> tracked = tracked_.checkpoint_words(tracked_count_);
    c.insert(c.end(), tracked.begin(), tracked.end());
    return c;
  }
  PetscErrorCode restore_case_counters(std::span<const PetscReal> c) override {
    PetscReal *scalars[] = {&next_sample_,  &deposit_t_,    nullptr,        &deposit_rms_,
                            &surface_,      &bulk_phi_,     &liquid_height_,
                            &reynolds_,     &shear_stress_, &shields_fine_, &shields_coarse_,
                            &last_heights_[0], &last_heights_[1]};
    constexpr std::size_t n = std::size(scalars);
    PetscFunctionBeginUser;
    for (std::size_t k = 0; k < n; ++k)
      if (scalars[k]) *scalars[k] = c[k];
    deposit_steps_ = static_cast<PetscInt>(c[2]);
    const PetscInt samples = static_cast<PetscInt>(c[n]);
    const auto deposited = c.subspan(n + 1, bins_);
    deposited_.phi.assign(deposited.begin(), deposited.end());
    // The profile sums over all ranks go to rank 0 (restore_case_rank_words replaces them by
    // each rank's own on the same rank count).
    const std::size_t sums = profiles_.sum_words();
    std::vector<PetscReal> mine(sums, 0.0);
    if (rank() == 0) mine.assign(c.begin() + n + 1 + bins_, c.begin() + n + 1 + bins_ + sums);
    PetscCall(profiles_.restore_sums(mine, samples));
    PetscCall(tracked_.restore(ctx_.comm, c.subspan(n + 1 + bins_ + sums), length().x()));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  std::vector<PetscReal> case_rank_words() const override { return profiles_.rank_sums(); }
  PetscErrorCode restore_case_rank_words(std::span<const PetscReal> words, bool same_ranks) override {
    PetscFunctionBeginUser;
    if (same_ranks) PetscCall(profiles_.restore_sums(words, profiles_.samples()));
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  PetscErrorCode after_step(PetscReal t) override {
    PetscFunctionBeginUser;
    if (t >= next_sample_ * (1 - 1e-12)) PetscCall(sample(t));
    PetscCall(stream_wise_balance(balance_));
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  std::vector<std::string> case_columns() const override {
    return {"mean_height_fine", "mean_height_coarse", "lid_force_x", "wall_force_x",
            "exchange_force_x", "liquid_momentum_x"};
  }
  PetscErrorCode case_values(std::vector<PetscReal> *values) override {
    *values = {last_heights_[fine_], last_heights_[coarse_], balance_[0], balance_[1],
               balance_[2], balance_[3]};
    return PETSC_SUCCESS;
  }

  PetscErrorCode finish_case(PetscReal t) override {
    PetscFunctionBeginUser;
    PetscCall(segregation_.close());
    PetscCall(tracks_.close());
    diag::BedProfiles::Result r;
    PetscCall(profiles_.result(&r));
    PetscCheck(r.samples > 0, ctx_.comm, PETSC_ERR_USER_INPUT,
               "No profile sample was taken between -segregation_average_start %g s and "
               "-t_final %g s; lower -segregation_average_start or -segregation_sample_interval",
               (double)average_start_, (double)t);
    PetscCall(io::write_csv(ctx_.comm, ctx_.output_dir + "/bed_profile.csv",
                            {"z", "phi", "phi_fine", "phi_coarse", "u_x", "phi_deposited"},
                            {r.z, r.phi, r.phi_class[fine_], r.phi_class[coarse_], r.velocity,
                             deposited_.phi}));
    PetscCall(write_summary(t, r.samples));
    PetscFunctionReturn(PETSC_SUCCESS);
  }

 private:
  Vec3 origin() const { return Vec3(grid_.origin()[0], grid_.origin()[1], grid_.origin()[2]); }
  Vec3 length() const { return Vec3(grid_.length()[0], grid_.length()[1], grid_.length()[2]); }
  PetscReal lid_speed() const { return grid_.boundary(5).velocity[0]; }

  PetscErrorCode read_options() {
    PetscFunctionBeginUser;
    deposit_friction_ = dem_.materials().pair(insertion_.body_material(), insertion_.body_material()).friction;
    PetscOptionsBegin(ctx_.comm, "", "Couette segregation scene", "");
    PetscCall(opt::integer(PetscOptionsObject, "-segregation_count", "Grains deposited",
                           count_, &count_, 1));
    struct RealOption {
      const char *name, *help;
      PetscReal *value;
      opt::Range range;
    };
    const RealOption reals[] = {
        {"-segregation_insert_height",
         "Top of the region the grains are placed in before they fall (m above the floor)",
         &insert_height_, opt::Positive},
        {"-segregation_deposit_time", "Longest deposition (DEM alone, before t = 0) (s)",
         &deposit_time_, opt::Positive},
        {"-segregation_settle_speed", "Deposition ends when the rms grain speed is below this (m/s)",
         &settle_speed_, opt::Positive},
        {"-segregation_deposit_friction",
         "Sliding friction of the grains (with each other and the walls) while they settle; "
         "default: theirs",
         &deposit_friction_, opt::NonNegative},
        {"-segregation_sample_interval",
         "Simulated time between samples of heights, tracks and profiles (s)", &sample_interval_,
         opt::Positive},
        {"-segregation_average_start", "Time from which the profiles are averaged (s)",
         &average_start_, opt::NonNegative}};
    for (const RealOption &o : reals)
      PetscCall(opt::real(PetscOptionsObject, o.name, o.help, *o.value, o.value, o.range));
    PetscCall(opt::integer(PetscOptionsObject, "-segregation_tracked",
                           "Coarse grains tracked from the surface to half the bed", tracked_count_,
                           &tracked_count_, 0));
    PetscCall(opt::integer(PetscOptionsObject, "-segregation_profile_bins",
                           "Height bins of the profiles over the box height", bins_, &bins_, 4));
    PetscOptionsEnd();
    PetscCheck(grid_.periodic(0) && !grid_.periodic(1) && !grid_.periodic(2), ctx_.comm,
               PETSC_ERR_USER_INPUT,
               "The Couette segregation box is periodic in x only: set -bc_xmin periodic "
               "-bc_xmax periodic and walls on the other sides");
    PetscCheck(dem_.walls().size() == 4 && dem_.walls().back()->name() == grid::side_name(5),
               ctx_.comm, PETSC_ERR_USER_INPUT,
               "The Couette segregation scene takes its floor, side walls and lid from the "
               "box walls of the coupled scene; remove -dem_walls and -coupled_box_walls false");
    PetscCheck(insert_height_ >= length().z(), ctx_.comm, PETSC_ERR_USER_INPUT,
               "-segregation_insert_height %g m is below the box top %g m: the grains are placed "
               "in the whole box and above it; use at least %g",
               (double)insert_height_, (double)length().z(), (double)length().z());
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  PetscErrorCode check_size_classes() {
    PetscFunctionBeginUser;
    const auto &d = insertion_.sizes().diameters;
    PetscCheck(d.size() == 2, ctx_.comm, PETSC_ERR_USER_INPUT,
               "The Couette segregation scene is bi-disperse: -dem_size_diameters needs two "
               "sizes (fine and coarse), not %zu",
               d.size());
    PetscCheck(d[0] != d[1], ctx_.comm, PETSC_ERR_USER_INPUT,
               "-dem_size_diameters gives two equal sizes %g m: fine and coarse must differ",
               (double)d[0]);
    fine_ = d[0] < d[1] ? 0 : 1;
    coarse_ = 1 - fine_;
    last_heights_.assign(2, 0.0);
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  // The material of the box walls (the lid is the last of them).
  int walls_material() { return dem_.walls().back()->material(); }

  PetscReal grain_density() const {
    return dem_.materials().material(insertion_.body_material()).density;
  }

  // Phase 1 (see the top of the file).
  // The liquid's cell velocities for stream_wise_balance on the grid's current layout: u^n
  // (of the next step's balance) from the fluid, and room for u^{n+1}.
  PetscErrorCode create_balance_velocities() {
    PetscFunctionBeginUser;
    PetscCall(VecDestroy(&previous_velocity_));
    PetscCall(VecDestroy(&velocity_));
    PetscCall(DMCreateGlobalVector(fluid_.vector_dm(), &previous_velocity_));
    PetscCall(VecDuplicate(previous_velocity_, &velocity_));
    PetscCall(fluid_.cell_velocity(previous_velocity_));
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  PetscErrorCode deposit() {
    PetscFunctionBeginUser;
    auto &particles = dem_.particles();
    const Vec3 lo = origin(), l = length();
    const Box region{lo, Vec3(lo.x() + l.x(), lo.y() + l.y(), lo.z() + insert_height_)};
    PetscInt placed;
    PetscCall(insertion_.insert(&particles, region, count_, Vec3::Zero(), &placed));
    PetscCheck(placed == count_, ctx_.comm, PETSC_ERR_USER_INPUT,
               "Only %" PetscInt_FMT " of -segregation_count %" PetscInt_FMT " grains fit at "
               "random below -segregation_insert_height %g m; raise it",
               placed, count_, (double)insert_height_);
    // The DEM alone: a halo of this phase (the base builds its own afterwards, with ghosts
    // cleared) and no lid over the falling grains.
    auto lid = std::move(dem_.walls().back());
    dem_.walls().pop_back();
    parallel::DemExchange exchange;
    PetscCall(exchange.setup(decomposition_));
    PetscCall(parallel::initial_rebuild(dem_, exchange, 0));
    parallel::connect(dem_, exchange);
    // Friction of the grains among themselves and with the walls while they settle.
    auto &materials = dem_.materials();
    const int grain = insertion_.body_material(), wall = walls_material();
    const dem::PairProperties grain_pair = materials.pair(grain, grain);
    const dem::PairProperties wall_pair = materials.pair(grain, wall);
    dem::PairProperties settling = grain_pair;
    settling.friction = deposit_friction_;
    materials.set_pair(grain, grain, settling);
    settling = wall_pair;
    settling.friction = deposit_friction_;
    materials.set_pair(grain, wall, settling);

    const Vec3 gravity = dem_.gravity();
    dem_.set_gravity(gravity * (1.0 - fluid_density() / grain_density()));
    // Settling is judged only after the free-fall time from the top of the region.
    const PetscReal fall_time = std::sqrt(2 * insert_height_ / dem_.gravity().norm());
    const double start = MPI_Wtime();
    PetscReal t = 0.0, rms = PETSC_MAX_REAL, dt = 0.0;
    PetscInt steps = 0;
    while (t < deposit_time_) {
      StepLimit limit;  // the contact time shortens as the grains speed up: every step
      PetscCall(dem_step_limit(dem_, &limit));
      dt = limit.dt;
      if (steps % 100 == 0) {
        PetscCall(rms_speed(&rms));
        if (t > fall_time && rms < settle_speed_) break;
        if (steps % 5000 == 0)
          PetscCall(PetscPrintf(ctx_.comm,
                                "Deposition: t = %.4f s, step %" PetscInt_FMT
                                ", dt %.3g s, rms speed %.3g m/s\n",
                                (double)t, steps, (double)dt, (double)rms));
      }
      PetscCall(dem_.step(dt));
      t += dt;
      ++steps;
    }
    PetscCall(rms_speed(&rms));
    materials.set_pair(grain, grain, grain_pair);
    materials.set_pair(grain, wall, wall_pair);
    dem_.set_gravity(gravity);
    dem_.set_exchange({}, {});
    particles.clear_ghosts();
    deposit_seconds_ = MPI_Wtime() - start;
    deposit_t_ = t;
    deposit_steps_ = steps;
    deposit_rms_ = rms;
    PetscCall(dem::check_body_count(ctx_.comm, particles, insertion_.inserted(), 0, t));
    PetscCall(PetscPrintf(ctx_.comm,
                          "Deposition: %" PetscInt_FMT " grains settled in %.4f s (%" PetscInt_FMT
                          " steps, %.1f s wall), rms speed %.3g m/s%s\n",
                          count_, (double)t, steps, deposit_seconds_, (double)rms,
                          rms < settle_speed_ ? "" : " (NOT below -segregation_settle_speed)"));
    // Every grain below the lid, which goes back.
    PetscReal top = PETSC_MIN_REAL;
    const auto &b = particles.bodies();
    for (PetscInt p = 0; p < particles.owned_bodies(); ++p)
      top = std::max(top, b.position[p].z() + 0.5 * b.diameter[p]);
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &top, 1, MPIU_REAL, MPI_MAX, ctx_.comm));
    const PetscReal lid_height = origin().z() + length().z();
    PetscCheck(top < lid_height, ctx_.comm, PETSC_ERR_USER_INPUT,
               "The deposited bed reaches z = %g m, above the lid at %g m: lower "
               "-segregation_count or raise the box (-domain_length)",
               (double)top, (double)lid_height);
    dem_.walls().push_back(std::move(lid));
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  // The stream-wise momentum balance of the liquid (collective). Per x-face the fluid solves
  // rho du/dt = -dp/dx + div(tau) + F_pf / eps (include/talus/flow/fluid.hpp); summed over the
  // faces of the box, periodic in x, the pressure telescopes away and div(tau) (uniform mu)
  // leaves the viscous forces of the walls on the liquid:
  //   d/dt sum rho u V = F_lid + F_walls + sum_c S_c V / eps_c,
  // with the wall shear of the solver's quadratic ghost, mu (8 u_wall - 9 q_0 + q_1) / (3 h) per
  // face area (q_0, q_1 the first two values from the wall, include/talus/grid/grid.hpp) and
  // F_pf = S + K (u^n - u^{n+1}) per cell (the exchange source and coefficient of the step just
  // taken; cell velocities, so within the faces' averaging of the cells). Called once per fluid
  // step (after_step): it then keeps u^{n+1} as the next step's u^n.
  // Out: lid force, floor + side-wall force, exchange force, sum rho u_x V (N, N, N, kg m/s).
  PetscErrorCode stream_wise_balance(PetscReal out[4]) {
    DM dm = grid_.face_dm(0);
    Vec local;
    flow::View u;
    flow::Box owned;
    const PetscScalar ****source, ****u_old, ****u_new;
    const PetscScalar ***eps, ***k;
    PetscFunctionBeginUser;
    PetscCall(fluid_.cell_velocity(velocity_));
    const auto &h = grid_.spacing();
    const auto &n = grid_.cells();
    const PetscReal mu = fluid_viscosity(), rho = fluid_density(), volume = grid_.cell_volume();
    PetscReal sums[4] = {0, 0, 0, 0};
    PetscCall(DMGetLocalVector(dm, &local));
    PetscCall(DMGlobalToLocal(dm, fluid_.velocity()[0], INSERT_VALUES, local));
    PetscCall(DMDAVecGetArrayRead(dm, local, &u.a));
    PetscCall(flow::owned_box(dm, &owned));
    flow::for_each(owned, [&](const flow::Index &p) {
      sums[3] += rho * PetscRealPart(u(p)) * volume;
      for (int side = 2; side < grid::n_sides; ++side) {  // ymin, ymax, zmin, zmax
        const int axis = side / 2;
        const bool high = side % 2 == 1;
        if (p[axis] != (high ? n[axis] - 1 : 0)) continue;
        const flow::Index second = flow::shifted(p, axis, high ? -1 : 1);
        const PetscReal wall = grid_.boundary(side).velocity[0];
        const PetscReal area = volume / h[axis];
        const PetscReal force = mu * (8 * wall - 9 * PetscRealPart(u(p)) +
                                      PetscRealPart(u(second))) / (3 * h[axis]) * area;
        sums[side == 5 ? 0 : 1] += force;
      }
    });
    PetscCall(DMDAVecRestoreArrayRead(dm, local, &u.a));
    PetscCall(DMRestoreLocalVector(dm, &local));
    PetscCall(flow::owned_box(grid_.cell_dm(), &owned));
    PetscCall(DMDAVecGetArrayDOFRead(fluid_.vector_dm(), source_, &source));
    PetscCall(DMDAVecGetArrayRead(grid_.cell_dm(), fluid_fraction_, &eps));
    PetscCall(DMDAVecGetArrayRead(grid_.cell_dm(), coefficient_, &k));
    PetscCall(DMDAVecGetArrayDOFRead(fluid_.vector_dm(), previous_velocity_, &u_old));
    PetscCall(DMDAVecGetArrayDOFRead(fluid_.vector_dm(), velocity_, &u_new));
    flow::for_each(owned, [&](const flow::Index &q) {
      const auto [i, j, l] = q;
      const PetscReal implicit = PetscRealPart(k[l][j][i]) *
                                 PetscRealPart(u_old[l][j][i][0] - u_new[l][j][i][0]);
      sums[2] += (PetscRealPart(source[l][j][i][0]) + implicit) * volume /
                 PetscRealPart(eps[l][j][i]);
    });
    PetscCall(DMDAVecRestoreArrayDOFRead(fluid_.vector_dm(), velocity_, &u_new));
    PetscCall(DMDAVecRestoreArrayDOFRead(fluid_.vector_dm(), previous_velocity_, &u_old));
    PetscCall(DMDAVecRestoreArrayRead(grid_.cell_dm(), coefficient_, &k));
    PetscCall(DMDAVecRestoreArrayRead(grid_.cell_dm(), fluid_fraction_, &eps));
    PetscCall(VecCopy(velocity_, previous_velocity_));
    PetscCall(DMDAVecRestoreArrayDOFRead(fluid_.vector_dm(), source_, &source));
    PetscCallMPI(MPI_Allreduce(sums, out, 4, MPIU_REAL, MPI_SUM, ctx_.comm));
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  PetscErrorCode rms_speed(PetscReal *rms) const {
    PetscFunctionBeginUser;
    const auto &b = dem_.particles().bodies();
    PetscReal sums[2] = {0, 0};
    for (PetscInt p = 0; p < dem_.particles().owned_bodies(); ++p) {
      sums[0] += b.velocity[p].squaredNorm();
      sums[1] += 1;
    }
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, sums, 2, MPIU_REAL, MPI_SUM, ctx_.comm));
    *rms = std::sqrt(sums[0] / std::max<PetscReal>(sums[1], 1));
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  // Phase 2 (see the top of the file).
  PetscErrorCode measure_bed() {
    PetscFunctionBeginUser;
    const Vec3 lo = origin(), l = length();
    profiles_.add_sample(diag::owned_grains(dem_.particles()));
    PetscCall(profiles_.result(&deposited_));
    profiles_.reset();
    PetscCall(diag::bed_surface_height(deposited_.z, deposited_.phi, profiles_.bin_height(),
                                       &surface_, &bulk_phi_));
    const PetscReal rho_f = fluid_density(), nu = fluid_viscosity() / rho_f;
    const auto &d = insertion_.sizes().diameters;
    const auto &gf = fluid_.gravity();
    const PetscReal g = std::sqrt(gf[0] * gf[0] + gf[1] * gf[1] + gf[2] * gf[2]);
    liquid_height_ = lo.z() + l.z() - surface_;
    const auto fine = diag::couette_numbers(lid_speed(), liquid_height_, nu, rho_f,
                                            grain_density(), g, d[fine_]);
    const auto coarse = diag::couette_numbers(lid_speed(), liquid_height_, nu, rho_f,
                                              grain_density(), g, d[coarse_]);
    reynolds_ = fine.reynolds;
    shear_stress_ = fine.shear_stress;
    shields_fine_ = fine.shields;
    shields_coarse_ = coarse.shields;
    PetscCall(PetscPrintf(ctx_.comm,
                          "Bed: surface %.3f mm (half the bulk packing %.3f), liquid above it "
                          "%.3f mm; lid %.4g m/s: Re = u h / nu = %.3f (paper 0.97), tau_b = "
                          "%.3g Pa, Shields fine %.3f (paper 0.45) coarse %.3f\n",
                          1e3 * (double)surface_, (double)bulk_phi_, 1e3 * (double)liquid_height_,
                          (double)lid_speed(), (double)reynolds_, (double)shear_stress_,
                          (double)shields_fine_, (double)shields_coarse_));
    const PetscReal half = lo.z() + 0.5 * (surface_ - lo.z());
    const Vec3 centre = lo + 0.5 * l;
    PetscCall(tracked_.select(ctx_.comm, &dem_.particles(), coarse_, tracked_count_, centre.x(),
                              centre.y(), surface_, half, l.x()));
    PetscCall(write_summary(0.0, 0));
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  // Phase 3: one sample of heights and tracks, and of the profiles once averaging has begun.
  PetscErrorCode sample(PetscReal t) {
    std::vector<PetscInt> count;
    std::vector<std::vector<PetscReal>> rows;
    PetscFunctionBeginUser;
    const auto grains = diag::owned_grains(dem_.particles());
    PetscCall(diag::mean_heights(ctx_.comm, grains, 2, &last_heights_, &count));
    PetscCheck(count[0] + count[1] == count_, ctx_.comm, PETSC_ERR_PLIB,
               "At t = %g s the run holds %" PetscInt_FMT " grains, not the %" PetscInt_FMT
               " deposited",
               (double)t, count[0] + count[1], count_);
    const PetscReal row[5] = {t, last_heights_[fine_], last_heights_[coarse_],
                              (PetscReal)count[fine_], (PetscReal)count[coarse_]};
    PetscCall(segregation_.row(row));
    PetscCall(tracked_.record(t, dem_.particles(), &rows));
    for (const auto &r : rows) PetscCall(tracks_.row(r));
    if (t >= average_start_ * (1 - 1e-12)) profiles_.add_sample(grains);
    next_sample_ += sample_interval_;
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  PetscErrorCode write_summary(PetscReal t, PetscInt samples) const {
    PetscMPIInt rank;
    PetscFunctionBeginUser;
    PetscCallMPI(MPI_Comm_rank(ctx_.comm, &rank));
    if (rank != 0) PetscFunctionReturn(PETSC_SUCCESS);
    const std::string path = ctx_.output_dir + "/segregation_summary.json";
    std::FILE *f = std::fopen(path.c_str(), "w");
    PetscCheck(f, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "Cannot write %s (check -output_dir)",
               path.c_str());
    const auto &d = insertion_.sizes().diameters;
    std::fprintf(f, "{\n  \"grains\": %d,\n  \"d_fine\": %.10g,\n  \"d_coarse\": %.10g,\n",
                 (int)count_, (double)d[fine_], (double)d[coarse_]);
    std::fprintf(f, "  \"deposition_time\": %.10g,\n  \"deposition_steps\": %d,\n",
                 (double)deposit_t_, (int)deposit_steps_);
    std::fprintf(f, "  \"deposition_rms_speed\": %.10g,\n  \"deposition_seconds\": %.4g,\n",
                 (double)deposit_rms_, deposit_seconds_);
    std::fprintf(f, "  \"bed_surface\": %.10g,\n  \"bulk_packing_fraction\": %.10g,\n",
                 (double)surface_, (double)bulk_phi_);
    std::fprintf(f, "  \"liquid_height\": %.10g,\n  \"lid_speed\": %.10g,\n",
                 (double)liquid_height_, (double)lid_speed());
    std::fprintf(f, "  \"bed_shear_stress\": %.10g,\n  \"reynolds\": %.10g,\n",
                 (double)shear_stress_, (double)reynolds_);
    std::fprintf(f, "  \"shields_fine\": %.10g,\n  \"shields_coarse\": %.10g,\n",
                 (double)shields_fine_, (double)shields_coarse_);
    std::fprintf(f, "  \"paper_reynolds\": %g,\n  \"paper_shields_fine\": %g,\n",
                 (double)kPaperReynolds, (double)kPaperShields);
    std::fprintf(f, "  \"tracked_ids\": [");
    for (std::size_t k = 0; k < tracked_.ids().size(); ++k)
      std::fprintf(f, "%s%lld", k ? ", " : "", (long long)tracked_.ids()[k]);
    std::fprintf(f, "],\n  \"t_end\": %.10g,\n  \"profile_samples\": %d\n}\n", (double)t,
                 (int)samples);
    std::fclose(f);
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  diag::BedProfiles profiles_;
  diag::BedProfiles::Result deposited_;
  diag::TrackedGrains tracked_;
  io::CsvWriter segregation_, tracks_;
  std::vector<PetscReal> checkpoint_profile_sums_;  // over all ranks, at the last checkpoint

  PetscInt count_ = 10236, tracked_count_ = 5, bins_ = 60;
  PetscReal insert_height_ = 0.075, deposit_time_ = 1.0, settle_speed_ = 5e-3, deposit_friction_ = 0;
  PetscReal sample_interval_ = 0.1, average_start_ = 0.0, next_sample_ = 0.0;
  std::int32_t fine_ = 0, coarse_ = 1;

  PetscReal deposit_t_ = 0, deposit_rms_ = 0;
  PetscInt deposit_steps_ = 0;
  PetscReal deposit_seconds_ = 0;
  PetscReal surface_ = 0, bulk_phi_ = 0, liquid_height_ = 0, reynolds_ = 0, shear_stress_ = 0;
  PetscReal shields_fine_ = 0, shields_coarse_ = 0;
  std::vector<PetscReal> last_heights_;
  // The liquid's stream-wise balance of the last step, and the cell velocities it needs.
  PetscReal balance_[4] = {0, 0, 0, 0};
  Vec previous_velocity_ = nullptr, velocity_ = nullptr;
};

}  // namespace

std::unique_ptr<Scene> make_couette_segregation() {
  return std::make_unique<CouetteSegregation>();
}

}  // namespace talus::scene
