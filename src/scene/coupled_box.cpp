// The shared part of the unresolved CFD-DEM scenes (see include/talus/scene/coupled_box.hpp).
#include "talus/scene/coupled_box.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "talus/core/log.hpp"
#include "talus/core/options.hpp"
#include "talus/parallel/balance.hpp"

namespace talus::scene {

namespace {
dem::Vec3 to_eigen(const grid::Vec3 &v) { return dem::Vec3(v[0], v[1], v[2]); }
}  // namespace

CoupledBox::~CoupledBox() {
  for (Vec *v : {&fluid_fraction_, &source_, &coefficient_, &velocity_local_, &pressure_local_,
                 &source_local_})
    VecDestroy(v);
}

PetscErrorCode CoupledBox::read_options() {
  const auto names = dem_.materials().names();
  PetscFunctionBeginUser;
  material_ = names.front();
  wall_material_ = names.back();
  PetscBool walls = box_walls_ ? PETSC_TRUE : PETSC_FALSE;
  PetscOptionsBegin(ctx_.comm, "", "Coupled CFD-DEM box", "");
  PetscCall(opt::choice(PetscOptionsObject, "-coupled_material", "Material of the bodies", names,
                        material_, &material_));
  PetscCall(opt::choice(PetscOptionsObject, "-coupled_wall_material",
                        "Material of the DEM walls on the box sides", names, wall_material_,
                        &wall_material_));
  PetscCall(opt::boolean(PetscOptionsObject, "-coupled_box_walls",
                         "A DEM plane wall on every non-periodic side of the fluid box", walls,
                         &walls));
  PetscCall(opt::real(PetscOptionsObject, "-coupled_dem_dt",
                      "DEM sub-step (s); 0 = the DEM contact-time limit", dem_dt_, &dem_dt_,
                      opt::NonNegative));
  PetscCall(opt::real(PetscOptionsObject, "-coupled_particle_cfl",
                      "Largest distance a sphere moves in one fluid step, in cells",
                      particle_cfl_, &particle_cfl_, opt::Positive));
  PetscOptionsEnd();
  box_walls_ = walls == PETSC_TRUE;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CoupledBox::add_box_walls(int wall_material) {
  PetscFunctionBeginUser;
  const dem::Vec3 lo = to_eigen(grid_.origin()), hi = lo + to_eigen(grid_.length());
  for (int side = 0; side < grid::n_sides; ++side) {
    const int axis = side / 2;
    if (grid_.periodic(axis)) continue;
    const bool high = side % 2 == 1;
    dem::Vec3 point = lo;
    point[axis] = high ? hi[axis] : lo[axis];
    const dem::Vec3 normal = (high ? -1.0 : 1.0) * dem::Vec3::Unit(axis);
    // A moving fluid wall (the lid) moves the DEM wall along with it: tangential part only.
    dem::Vec3 velocity = dem::Vec3::Zero();
    if (grid_.boundary(side).type == grid::BoundaryType::wall) {
      velocity = to_eigen(grid_.boundary(side).velocity);
      velocity[axis] = 0.0;
    }
    dem_.walls().push_back(
        dem::make_plane_wall(grid::side_name(side), wall_material, point, normal, velocity));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CoupledBox::initial_state() {
  MPI_Comm comm = ctx_.comm;
  PetscFunctionBeginUser;
  PetscCall(log::stage("Fluid", &fluid_stage_));
  PetscCall(log::stage("DEM", &dem_stage_));
  PetscCall(log::stage("Coupling", &coupling_stage_));
  PetscCall(log::event("CplRepartition", &repartition_event_));
  PetscCheck(!fluid_.variable_density(), comm, PETSC_ERR_USER_INPUT,
             "The coupled scenes take one fluid of uniform density (-fluid_rho); the density "
             "varies in space here");
  PetscCall(VecMax(fluid_.density(), nullptr, &rho_f_));
  PetscCall(VecMax(fluid_.viscosity(), nullptr, &mu_f_));

  // DEM: the fluid's gravity, its box as walls and decomposition.
  PetscCall(dem_.setup_from_options(comm));
  PetscCall(read_options());
  const dem::Vec3 g = to_eigen(fluid_.gravity());
  PetscBool dem_gravity_set;
  PetscCall(PetscOptionsHasName(nullptr, nullptr, "-dem_gravity", &dem_gravity_set));
  PetscCheck(!dem_gravity_set || (dem_.gravity() - g).norm() <= 1e-12 * (1 + g.norm()), comm,
             PETSC_ERR_USER_INPUT,
             "-dem_gravity %g,%g,%g differs from the fluid's gravity %g,%g,%g (-gravity, "
             "-channel_slope): in a coupled scene both phases feel the same gravity; remove "
             "-dem_gravity",
             (double)dem_.gravity().x(), (double)dem_.gravity().y(), (double)dem_.gravity().z(),
             (double)g.x(), (double)g.y(), (double)g.z());
  dem_.set_gravity(g);
  const int body_material = body_material_ = dem_.materials().index(material_);
  if (box_walls_) PetscCall(add_box_walls(dem_.materials().index(wall_material_)));
  const dem::Vec3 origin = to_eigen(grid_.origin()), length = to_eigen(grid_.length());
  PetscCall(decomposition_.setup_from_dmda(grid_.cell_dm(), origin, length));
  auto &particles = dem_.particles();
  PetscCall(insertion_.setup(comm, &particles, body_material,
                             dem_.materials().material(body_material).density));
  insertion_.set_owner(
      [this](const dem::Vec3 &x) { return decomposition_.owner(x) == decomposition_.rank(); });
  // Along periodic axes bodies may stand beyond the box between migrations (which wrap them).
  insertion_.set_periodic({grid_.periodic(0), grid_.periodic(1), grid_.periodic(2)},
                          dem::Box{origin, origin + length});
  dem::Box domain{origin, origin + length};
  for (int d = 0; d < 3; ++d)
    if (grid_.periodic(d)) domain.lo[d] = -PETSC_MAX_REAL, domain.hi[d] = PETSC_MAX_REAL;
  PetscCall(removal_.setup(comm, insertion_.sizes(), domain, ctx_.output_dir));

  // Coupling on the fluid's cells.
  PetscCall(coupling_.set_from_options(comm));
  PetscCall(create_coupling_fields());
  PetscCall(parallel::read_balance_options(comm, &balance_options_));

  PetscCall(setup_case());
  // Batches due at t = 0 belong to the initial state: inserted in one fluid step they would
  // push their volume of liquid away within that step (VANS continuity, d(eps)/dt).
  PetscCall(insertion_.step(&particles, 0.0, PETSC_SMALL * ctx_.dt_max));
  // The bodies are placed (a case like the Couette bed deposited them on the grid's even split
  // of cells): the split of the run follows their work. A restart takes the checkpoint's split
  // instead (load_checkpoint), as its bodies are not here yet.
  if (!ctx_.restarting) PetscCall(balance_at_setup());

  PetscCall(dem_exchange_.setup(decomposition_));
  PetscCall(parallel::initial_rebuild(dem_, dem_exchange_, 0));
  PetscCall(connect_dem());
  PetscCall(update_fluid_fraction());

  PetscCall(coupling_writer_.setup(grid_.cell_dm(), grid_.origin(), grid_.spacing(),
                                   ctx_.output_dir, "coupling"));
  PetscCall(particle_writer_.setup(comm, ctx_.output_dir));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CoupledBox::create_coupling_fields() {
  PetscFunctionBeginUser;
  for (Vec *v : {&fluid_fraction_, &source_, &coefficient_, &velocity_local_, &pressure_local_,
                 &source_local_})
    PetscCall(VecDestroy(v));
  PetscCall(coupling::CellLayout::create(grid_.cell_dm(), grid_.origin(), grid_.spacing(),
                                         &layout_));
  PetscCall(coupling_.setup(layout_));
  PetscCall(DMCreateGlobalVector(grid_.cell_dm(), &fluid_fraction_));
  PetscCall(DMCreateGlobalVector(grid_.cell_dm(), &coefficient_));
  PetscCall(DMCreateLocalVector(grid_.cell_dm(), &pressure_local_));
  PetscCall(DMCreateGlobalVector(fluid_.vector_dm(), &source_));
  PetscCall(DMCreateLocalVector(coupling_.vector_dm(), &velocity_local_));
  PetscCall(DMCreateLocalVector(coupling_.vector_dm(), &source_local_));
  PetscCall(PetscObjectSetName((PetscObject)fluid_fraction_, "fluid_fraction"));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CoupledBox::repartition() {
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(repartition_event_, 0, 0, 0, 0));
  PetscCall(repartition_fluid());
  PetscCall(create_coupling_fields());
  // The coupling samples the last update's fluid fraction (eps^{n+1}, which the fluid holds)
  // until the next update, as after a restart; the source and coefficient are made anew by
  // the next step before anything reads them.
  PetscCall(VecCopy(fluid_.fluid_fraction(), fluid_fraction_));
  PetscCall(coupling_.restore_fluid_fraction(fluid_fraction_));
  PetscCall(repartition_case());
  PetscCall(PetscLogEventEnd(repartition_event_, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CoupledBox::balance_at_setup() {
  PetscFunctionBeginUser;
  if (balance_options_.axis >= 0 && decomposition_.size() > 1) {
    PetscCall(parallel::rebalance_grid(grid_, decomposition_, dem_.particles(), balance_options_));
    PetscCall(repartition());
  }
  PetscCall(parallel::work_imbalance(decomposition_, dem_.particles(), balance_options_.sphere_cost, &work_imbalance_));
  // Which axes are split, and where (cells per rank), so a user sees what to balance along.
  std::string split;
  for (int d = 0; d < 3; ++d) {
    split += std::string(d ? ", " : "") + char('x' + d) + ":";
    for (PetscInt n : decomposition_.ranges(d)) split += " " + std::to_string(n);
  }
  PetscCall(PetscPrintf(ctx_.comm,
                        "Work max/mean at set-up over %d ranks (sphere cost %.3g cells): %.3f; "
                        "cells per rank %s%s\n",
                        (int)decomposition_.size(), (double)balance_options_.sphere_cost,
                        (double)work_imbalance_, split.c_str(),
                        balance_options_.axis < 0 ? " (-dem_balance_axis none: the grid's split)" : ""));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CoupledBox::place_body(dem::NewBody b) {
  PetscFunctionBeginUser;
  // Ids above 2^40, so they never meet the insertion's (counted from 0).
  b.id = (std::int64_t(1) << 40) + placed_++;
  if (b.density == 0) {
    b.material = body_material_;
    b.density = dem_.materials().material(body_material_).density;
  }
  if (decomposition_.owner(b.position) == decomposition_.rank())
    PetscCall(dem_.particles().add_body(b));
  PetscFunctionReturn(PETSC_SUCCESS);
}

bool CoupledBox::clumps() const {
  const auto &templates = dem_.particles().templates();
  return std::any_of(templates.begin(), templates.end(),
                     [](const dem::BodyTemplate &t) { return !t.is_single_sphere(); });
}

PetscErrorCode CoupledBox::sphere_view(coupling::SphereView *view) {
  if (clumps()) return body_spheres_.view(dem_.particles(), view);
  return coupling::single_sphere_view(dem_.particles(), view);
}

PetscErrorCode CoupledBox::sample(const coupling::SphereView &view) {
  auto &b = dem_.particles().bodies();
  PetscFunctionBeginUser;
  const auto velocities = clumps() ? body_spheres_.velocities(dem_.particles())
                                   : std::span<const dem::Vec3>(b.velocity.data(), view.size());
  PetscCall(coupling_.sample_fluid(view, velocities, velocity_local_, pressure_local_, rho_f_,
                                   mu_f_, source_local_));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CoupledBox::connect_dem() {
  PetscFunctionBeginUser;
  // A rebuild (migration reorders the spheres) first deposits the drag impulses so far, and
  // the fluid is sampled again after it.
  parallel::RebuildHooks hooks;
  hooks.before = [this]() -> PetscErrorCode {
    coupling::SphereView view;
    PetscFunctionBeginUser;
    PetscCall(sphere_view(&view));
    PetscCall(coupling_.deposit_impulses(view));
    PetscFunctionReturn(PETSC_SUCCESS);
  };
  hooks.after = [this]() -> PetscErrorCode {
    coupling::SphereView view;
    PetscFunctionBeginUser;
    PetscCall(sphere_view(&view));
    PetscCall(sample(view));
    PetscFunctionReturn(PETSC_SUCCESS);
  };
  parallel::connect(dem_, dem_exchange_, hooks);
  dem_.set_velocity_kick([this](PetscReal h) -> PetscErrorCode {
    auto &b = dem_.particles().bodies();
    coupling::SphereView view;
    PetscFunctionBeginUser;
    PetscCall(sphere_view(&view));
    if (clumps()) {
      PetscCall(coupling_.kick_bodies(view, b, dem_.particles().owned_bodies(), h, dem_.gravity()));
      PetscFunctionReturn(PETSC_SUCCESS);
    }
    const std::size_t n = view.size();
    PetscCall(coupling_.kick(view, h, dem_.gravity(), std::span<const dem::Vec3>(b.force.data(), n),
                             std::span<dem::Vec3>(b.velocity.data(), n)));
    PetscFunctionReturn(PETSC_SUCCESS);
  });
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CoupledBox::update_fluid_fraction() {
  coupling::SphereView view;
  PetscFunctionBeginUser;
  PetscCall(sphere_view(&view));
  PetscCall(coupling_.update_fluid_fraction(view, fluid_fraction_));
  if (matrix_fluid_fraction_ != 1.0) PetscCall(VecScale(fluid_fraction_, matrix_fluid_fraction_));
  PetscReal eps_min;
  PetscCall(VecMin(fluid_fraction_, nullptr, &eps_min));
  phi_max_ = 1.0 - eps_min;
  PetscCall(fluid_.set_fluid_fraction(fluid_fraction_));
  eps_bodies_ = body_count();
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CoupledBox::max_particle_speed(PetscReal *speed) const {
  const auto &b = dem_.particles().bodies();
  const auto &x = dem_.particles().spheres().position;
  PetscFunctionBeginUser;
  PetscReal v2 = 0.0;
  for (PetscInt i = 0; i < dem_.particles().owned_bodies(); ++i) {
    if (b.sphere_count[i] == 1) {
      v2 = std::max(v2, b.velocity[i].squaredNorm());
      continue;
    }
    // A clump's spheres also move with its rotation: what moves them through the cells.
    for (PetscInt p = b.first_sphere[i]; p < b.first_sphere[i] + b.sphere_count[i]; ++p)
      v2 = std::max(v2, (b.velocity[i] + b.angular_velocity[i].cross(x[p] - b.position[i]))
                            .squaredNorm());
  }
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &v2, 1, MPIU_REAL, MPI_MAX, ctx_.comm));
  *speed = std::sqrt(v2);
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CoupledBox::stable_step(StepLimit *limit) {
  PetscReal speed;
  PetscFunctionBeginUser;
  PetscCall(FluidBox::stable_step(limit));
  PetscCall(max_particle_speed(&speed));
  const auto &h = grid_.spacing();
  PetscReal h_min = PETSC_MAX_REAL;
  for (int d = 0; d < 3; ++d)
    if (!grid_.flat(d)) h_min = std::min(h_min, h[d]);
  if (speed > 0 && particle_cfl_ * h_min / speed < limit->dt) {
    limit->dt = particle_cfl_ * h_min / speed;
    limit->reason = "particle CFL (-coupled_particle_cfl)";
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CoupledBox::step(PetscReal t, PetscReal dt) {
  auto &particles = dem_.particles();
  coupling::SphereView view;
  PetscFunctionBeginUser;
  // 1. Bodies in and out, with ghosts cleared; then migration and a new halo.
  PetscCall(PetscLogStagePush(dem_stage_));
  particles.clear_ghosts();
  PetscCall(removal_.step(&particles, t));
  PetscCall(insertion_.step(&particles, t, dt));
  PetscCall(dem::check_body_count(ctx_.comm, particles, insertion_.inserted() + placed_,
                                  removal_.removed(), t));
  // Every -dem_balance_interval steps: the imbalance in the log, and a new split of the grid
  // when it is too high; the rebuild below then migrates the bodies to it.
  bool due;
  PetscCall(parallel::balance_check(decomposition_, particles, balance_options_, steps_, &due,
                                    &work_imbalance_, split_pending_));
  split_pending_ = false;
  if (due) {
    PetscCall(parallel::rebalance_grid(grid_, decomposition_, particles, balance_options_));
    PetscCall(repartition());
    // The column holds measurements only (work_imbalance), the same as a run without an axis.
    PetscCall(parallel::work_imbalance(decomposition_, particles, balance_options_.sphere_cost, &work_imbalance_));
  }
  dem_exchange_.set_skin(dem_.skin());
  PetscCall(dem_exchange_.rebuild(particles, &dem_.contact_history(), steps_));
  PetscCall(PetscLogStagePop());

  // 2. The fluid at the spheres, held over the step.
  PetscCall(PetscLogStagePush(coupling_stage_));
  if (eps_bodies_ != body_count()) {
    PetscCall(sphere_view(&view));
    PetscCall(coupling_.update_fluid_fraction(view, fluid_fraction_));
  }
  PetscCall(fluid_.cell_velocity(cell_velocity_));
  PetscCall(DMGlobalToLocal(coupling_.vector_dm(), cell_velocity_, INSERT_VALUES, velocity_local_));
  PetscCall(DMGlobalToLocal(grid_.cell_dm(), fluid_.pressure(), INSERT_VALUES, pressure_local_));
  // The source the step that made this pressure took: the gradient splits it between half cells.
  PetscCall(DMGlobalToLocal(coupling_.vector_dm(), fluid_.momentum_source(), INSERT_VALUES,
                            source_local_));
  PetscCall(sphere_view(&view));
  PetscCall(sample(view));
  PetscCall(PetscLogStagePop());

  // 3. DEM sub-steps with the coupling's kick.
  PetscCall(PetscLogStagePush(dem_stage_));
  // Equal sub-steps over what is left of the fluid step, re-planned when the DEM limit (it
  // falls as the particles speed up) no longer admits them.
  substeps_ = 0;
  for (PetscReal left = dt, h = 0; left > 1e-12 * dt; left -= h, ++substeps_) {
    PetscReal dt_dem = dem_dt_;
    if (dt_dem == 0) {
      dem::StepLimitInfo info;
      PetscCall(dem_.stable_step(&info));
      dt_dem = info.dt;
    }
    if (h == 0 || h > dt_dem) h = left / std::ceil(left / dt_dem * (1 - 1e-12));
    h = std::min(h, left);
    PetscCall(dem_.step(h));
  }
  PetscCall(PetscLogStagePop());

  // 4. Fluid fraction at the new positions and the exchange fields.
  PetscCall(PetscLogStagePush(coupling_stage_));
  PetscCall(update_fluid_fraction());
  PetscCall(sphere_view(&view));
  PetscCall(coupling_.exchange_fields(view, dt, source_, coefficient_, velocity_local_));
  PetscCall(fluid_.set_momentum_exchange(source_, coefficient_));
  // Balance: the momentum the fluid receives, sum_c S_c V_c dt, against the particles' drag.
  PetscReal sums[6];
  for (int c = 0; c < 3; ++c) {
    PetscScalar s;
    PetscCall(VecStrideSum(source_, c, &s));
    sums[c] = PetscRealPart(s) * grid_.cell_volume() * dt;
    sums[3 + c] = coupling_.last_step_impulse()[c];
  }
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, sums + 3, 3, MPIU_REAL, MPI_SUM, ctx_.comm));
  const dem::Vec3 fluid_gain(sums[0], sums[1], sums[2]), impulse(sums[3], sums[4], sums[5]);
  drag_ = impulse / dt;
  fluid_force_ = coupling_.last_step_fluid_impulse() / dt;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, fluid_force_.data(), 3, MPIU_REAL, MPI_SUM, ctx_.comm));
  balance_ = impulse.norm() > 0 ? (fluid_gain + impulse).norm() / impulse.norm() : 0.0;
  PetscCall(PetscLogStagePop());

  // 5. The fluid step.
  PetscCall(PetscLogStagePush(fluid_stage_));
  if (coupling_.fluid_step_iterated())
    PetscCall(iterated_fluid_step(t, dt));
  else
    PetscCall(FluidBox::step(t, dt));
  PetscCall(PetscLogStagePop());
  ++steps_;
  PetscCall(after_step(t + dt));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CoupledBox::iterated_fluid_step(PetscReal t, PetscReal dt) {
  auto &iterated = coupling_.iterated_drag();
  PetscFunctionBeginUser;
  // cell_velocity_ holds u^n (step 2). Every take but the first starts from the kept state.
  const PetscReal implicit_viscosity =
      fluid_.implicit_viscosity() ? flow::ViscousSolver::theta * mu_f_ : 0.0;
  PetscCall(iterated.begin_step(coefficient_, fluid_fraction_, rho_f_, dt, implicit_viscosity,
                                cell_velocity_, source_));
  PetscCall(fluid_.keep_state());
  bool first = true;
  const coupling::SmoothedImplicitDrag::Take take = [&](Vec source,
                                                       Vec velocity) -> PetscErrorCode {
    PetscFunctionBeginUser;
    if (!first) PetscCall(fluid_.restore_state());
    first = false;
    PetscCall(fluid_.set_momentum_exchange(source, coefficient_));
    PetscCall(FluidBox::step(t, dt));
    PetscCall(fluid_.cell_velocity(velocity));
    PetscFunctionReturn(PETSC_SUCCESS);
  };
  PetscCall(iterated.solve(take));
  PetscFunctionReturn(PETSC_SUCCESS);
}

std::vector<std::string> CoupledBox::series_columns() const {
  auto columns = FluidBox::series_columns();
  for (const char *c : {"bodies", "particle_ke", "phi_max", "substeps", "drag_x", "drag_y",
                        "drag_z", "balance", "fluid_force_x", "fluid_force_y", "fluid_force_z",
                        "work_imbalance"})
    columns.push_back(c);
  for (const auto &c : case_columns()) columns.push_back(c);
  return columns;
}

PetscErrorCode CoupledBox::series_values(std::vector<PetscReal> *values) {
  std::vector<PetscReal> more;
  PetscFunctionBeginUser;
  PetscCall(FluidBox::series_values(values));
  PetscReal ke = dem_.kinetic_energy();
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &ke, 1, MPIU_REAL, MPI_SUM, ctx_.comm));
  const PetscReal bodies = static_cast<PetscReal>(body_count());
  for (PetscReal v : {bodies, ke, phi_max_, static_cast<PetscReal>(substeps_), drag_.x(),
                      drag_.y(), drag_.z(), balance_, fluid_force_.x(), fluid_force_.y(),
                      fluid_force_.z(), work_imbalance_})
    values->push_back(v);
  PetscCall(case_values(&more));
  values->insert(values->end(), more.begin(), more.end());
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CoupledBox::progress(std::string *line) {
  char text[160];
  PetscFunctionBeginUser;
  PetscCall(FluidBox::progress(line));
  std::snprintf(text, sizeof text, "  bodies %" PetscInt_FMT "  DEM sub-steps %" PetscInt_FMT
                "  phi_max %.3f",
                body_count(), substeps_, (double)phi_max_);
  *line += text;
  if (coupling_.fluid_step_iterated()) {
    std::snprintf(text, sizeof text, "  fluid takes %" PetscInt_FMT " (residual %.1e)",
                  coupling_.iterated_drag().takes(), (double)coupling_.iterated_drag().residual());
    *line += text;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CoupledBox::write_snapshot(PetscInt index, PetscReal t) {
  PetscFunctionBeginUser;
  PetscCall(FluidBox::write_snapshot(index, t));
  const std::vector<io::NamedField> fields{{"fluid_fraction", fluid_fraction_},
                                           {"momentum_source", source_},
                                           {"drag_coefficient", coefficient_}};
  PetscCall(coupling_writer_.write(index, t, fields));
  PetscCall(particle_writer_.write(index, t, dem_.particles()));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CoupledBox::finish(PetscReal t) {
  PetscFunctionBeginUser;
  PetscCall(removal_.finish(t));
  PetscCall(FluidBox::finish(t));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CoupledBox::save_checkpoint(PetscViewer hdf5) {
  PetscFunctionBeginUser;
  PetscCall(FluidBox::save_checkpoint(hdf5));
  std::vector<PetscReal> counters{static_cast<PetscReal>(placed_),
                                  static_cast<PetscReal>(eps_bodies_),
                                  static_cast<PetscReal>(steps_), work_imbalance_};
  const std::vector<PetscReal> more = case_counters();
  counters.insert(counters.end(), more.begin(), more.end());
  // This rank's words: the case's, after their number, so that a restart on the same rank
  // count always gets some back (on another it gets none: load_dem). The coupling's per-body
  // state is in the bodies' rows (dem::FluidStepMotion).
  std::vector<PetscReal> words = case_rank_words();
  words.insert(words.begin(), static_cast<PetscReal>(words.size()));
  PetscCall(parallel::save_dem(hdf5, dem_state(), counters, words));
  PetscCall(parallel::save_balance_ranges(hdf5, "/dem", decomposition_, balance_options_));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CoupledBox::load_checkpoint(PetscViewer hdf5) {
  constexpr std::size_t own = 4;  // placed_, eps_bodies_, steps_, work_imbalance_
  std::vector<PetscReal> counters, words;
  std::vector<PetscInt> ranges;
  PetscFunctionBeginUser;
  // The split the checkpoint's run had (re-balanced during the run: another than the set-up's),
  // before the fields and the bodies come back, so they return to the ranks that saved them.
  PetscCall(parallel::load_balance_ranges(hdf5, "/dem", decomposition_, balance_options_, &ranges));
  if (!ranges.empty()) {
    PetscCall(parallel::set_grid_ranges(grid_, decomposition_, balance_options_.axis, ranges));
    PetscCall(repartition());
  }
  // Another rank count (or a run saved without an axis): the first step balances anew.
  split_pending_ = ranges.empty() && balance_options_.axis >= 0;
  PetscCall(FluidBox::load_checkpoint(hdf5));
  PetscCall(parallel::load_dem(hdf5, decomposition_, dem_state(), own + case_counters().size(),
                               &counters, &words));
  // Empty on another rank count (see save_checkpoint for the layout).
  const bool same_ranks = !words.empty();
  PetscCheck(!same_ranks || static_cast<std::size_t>(words[0]) + 1 == words.size(), PETSC_COMM_SELF,
             PETSC_ERR_FILE_UNEXPECTED,
             "The checkpoint's scene state of this rank is truncated: the file is corrupt.");
  const std::span<const PetscReal> all(words);
  placed_ = static_cast<PetscInt>(counters[0]);
  eps_bodies_ = static_cast<PetscInt>(counters[1]);
  steps_ = static_cast<PetscInt>(counters[2]);
  work_imbalance_ = counters[3];
  PetscCall(restore_case_counters(std::span<const PetscReal>(counters).subspan(own)));
  PetscCall(restore_case_rank_words(same_ranks ? all.subspan(1) : all, same_ranks));
  // The fluid holds the last update's fluid fraction, eps^{n+1}: the coupling takes it back.
  PetscCall(VecCopy(fluid_.fluid_fraction(), fluid_fraction_));
  PetscCall(coupling_.restore_fluid_fraction(fluid_fraction_));
  PetscReal eps_min;
  PetscCall(VecMin(fluid_fraction_, nullptr, &eps_min));
  phi_max_ = 1.0 - eps_min;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CoupledBox::layer_means(Vec field, int axis, std::vector<PetscReal> *means) const {
  flow::Box owned;
  flow::View a;
  PetscFunctionBeginUser;
  const PetscInt layers = grid_.cells()[axis];
  std::vector<PetscReal> sums(2 * layers, 0.0);  // the values' sums, then the cell counts
  PetscCall(flow::owned_box(grid_.cell_dm(), &owned));
  PetscCall(DMDAVecGetArrayRead(grid_.cell_dm(), field, &a.a));
  flow::for_each(owned, [&](const flow::Index &q) {
    sums[q[axis]] += PetscRealPart(a(q));
    sums[layers + q[axis]] += 1;
  });
  PetscCall(DMDAVecRestoreArrayRead(grid_.cell_dm(), field, &a.a));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, sums.data(), static_cast<PetscMPIInt>(sums.size()),
                             MPIU_REAL, MPI_SUM, ctx_.comm));
  means->resize(layers);
  for (PetscInt k = 0; k < layers; ++k) (*means)[k] = sums[k] / sums[layers + k];
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace talus::scene
