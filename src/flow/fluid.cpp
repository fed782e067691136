// The variable-density projection method (see include/talus/flow/fluid.hpp).
#include "talus/flow/fluid.hpp"

#include <cmath>

#include "talus/core/log.hpp"
#include "talus/core/options.hpp"
#include "talus/flow/viscous.hpp"
#include "talus/parallel/field_transfer.hpp"

namespace talus::flow {

namespace {

constexpr const char *component_names[3] = {"u", "v", "w"};

// The first owned value of a DMDA Vec (any dof) that fails `ok`, agreed on by every rank (the
// lowest rank holding one reports): its grid index, component and value.
struct BadValue {
  bool found = false;
  Index where{};
  PetscInt component = 0;
  PetscReal value = 0.0;
};

template <class Ok>
PetscErrorCode find_bad_value(DM dm, Vec v, Ok ok, BadValue *bad) {
  PetscInt dof;
  Box owned;
  const PetscScalar *const *const *const *a;
  BadValue mine;
  PetscFunctionBeginUser;
  PetscCall(DMDAGetInfo(dm, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, &dof,
                        nullptr, nullptr, nullptr, nullptr, nullptr));
  PetscCall(owned_box(dm, &owned));
  PetscCall(DMDAVecGetArrayDOFRead(dm, v, &a));
  for_each(owned, [&](const Index &p) {
    for (PetscInt c = 0; c < dof && !mine.found; ++c) {
      const PetscReal value = PetscRealPart(a[p[2]][p[1]][p[0]][c]);
      if (!ok(value)) mine = BadValue{true, p, c, value};
    }
  });
  PetscCall(DMDAVecRestoreArrayDOFRead(dm, v, &a));
  MPI_Comm comm = PetscObjectComm(reinterpret_cast<PetscObject>(v));
  PetscMPIInt rank, reporter;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  const PetscMPIInt candidate = mine.found ? rank : PETSC_MPI_INT_MAX;
  PetscCallMPI(MPI_Allreduce(&candidate, &reporter, 1, MPI_INT, MPI_MIN, comm));
  *bad = BadValue{};
  if (reporter == PETSC_MPI_INT_MAX) PetscFunctionReturn(PETSC_SUCCESS);
  PetscReal buffer[5] = {(PetscReal)mine.where[0], (PetscReal)mine.where[1],
                         (PetscReal)mine.where[2], (PetscReal)mine.component, mine.value};
  PetscCallMPI(MPI_Bcast(buffer, 5, MPIU_REAL, reporter, comm));
  *bad = BadValue{true, {(PetscInt)buffer[0], (PetscInt)buffer[1], (PetscInt)buffer[2]},
                  (PetscInt)buffer[3], buffer[4]};
  PetscFunctionReturn(PETSC_SUCCESS);
}

// The advective form: adds u_c (div u) to -div(u u_c) on each face, div u being the mean of
// the two cells beside the face, which is exactly the divergence of the transport velocities
// over the face's control volume in the flux loop of advection.hpp. So a uniform u_c stays
// uniform whatever div u is, for every registered scheme.
void add_advective_correction(const MomentumStencil &s, const View &div) {
  for (int c = 0; c < 3; ++c) {
    if (!s.active[c]) continue;
    for_each(s.faces[c], [&](const Index &p) {
      s.out[c](p) += s.u[c](p) * 0.5 * (div(p) + div(shifted(p, c, -1)));
    });
  }
}

}  // namespace

Fluid::~Fluid() { (void)destroy_fields(); }

PetscErrorCode Fluid::destroy_fields() {
  PetscFunctionBeginUser;
  for (int c = 0; c < 3; ++c) {
    for (Vec *v : {&u_[c], &u_local_[c], &rhs_[c], &rhs_old_[c], &viscous_rhs_[c]}) PetscCall(VecDestroy(v));
  }
  for (Vec *v : {&phi_, &rho_, &mu_, &nu_t_, &mu_eff_, &nu_, &div_, &poisson_rhs_, &rho_local_,
                 &mu_local_, &phi_local_, &eps_, &eps_old_, &eps_local_, &div_local_, &source_,
                 &source_local_, &drag_, &drag_local_, &phi_reference_})
    PetscCall(VecDestroy(v));
  PetscCall(DMDestroy(&vector_dm_));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Fluid::read_options() {
  PetscFunctionBeginUser;
  PetscOptionsBegin(grid_->comm(), "", "Fluid properties and flow solver", "");
  PetscCall(opt::real(PetscOptionsObject, "-fluid_rho", "Fluid density (kg/m^3)", rho0_, &rho0_,
                      opt::Positive));
  PetscCall(opt::real(PetscOptionsObject, "-fluid_mu", "Fluid dynamic viscosity (Pa s)", mu0_,
                      &mu0_, opt::Positive));
  PetscCall(opt::real_list(PetscOptionsObject, "-gravity", "Gravity gx,gy,gz (m/s^2)",
                           grid::Vec3{0, 0, -9.81}, gravity_));
  PetscCall(opt::real(PetscOptionsObject, "-channel_slope",
                      "Channel slope (rise over run): tilts gravity about y so +x runs downhill",
                      channel_slope_, &channel_slope_, opt::NonNegative));
  PetscCall(opt::real(PetscOptionsObject, "-cfl", "Advective CFL number of adaptive stepping",
                      cfl_target_, &cfl_target_, opt::Range{0.0, 1.0, true, false}));
  PetscCall(opt::choice(PetscOptionsObject, "-flow_advection", "Momentum advection scheme",
                        advection_schemes().names(), advection_name_, &advection_name_));
  PetscCall(opt::choice(PetscOptionsObject, "-flow_viscous",
                        "Viscous term: explicit (AB2) or implicit (Crank-Nicolson, KSP prefix "
                        "viscous_)",
                        {"explicit", "implicit"}, viscous_name_, &viscous_name_));
  PetscCall(opt::choice(PetscOptionsObject, "-turbulence_model", "Turbulence model",
                        turbulence::models().names(), turbulence_name_, &turbulence_name_));
  PetscCall(opt::integer(PetscOptionsObject, "-flow_debug_nan_step",
                         "Testing hook: write a NaN into u after this step (0 = off)",
                         debug_nan_step_, &debug_nan_step_, 0));
  PetscOptionsEnd();
  implicit_viscous_ = viscous_name_ == "implicit";
  const PetscReal theta = std::atan(channel_slope_);
  const grid::Vec3 g = gravity_;
  gravity_[0] = g[0] * std::cos(theta) - g[2] * std::sin(theta);
  gravity_[2] = g[0] * std::sin(theta) + g[2] * std::cos(theta);
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Fluid::setup(const grid::Grid &grid) {
  PetscFunctionBeginUser;
  grid_ = &grid;
  PetscCall(read_options());
  PetscCall(advection_schemes().create(grid.comm(), advection_name_, &advection_));
  PetscCall(turbulence::models().create(grid.comm(), turbulence_name_, &turbulence_));
  PetscCall(turbulence_->setup(grid));
  PetscCall(log::event("FluidAdvect", &advect_event_));
  PetscCall(log::event("FluidViscous", &viscous_event_));
  PetscCall(log::event("FluidProject", &project_event_));
  PetscCall(log::event("TurbEddyVisc", &turbulence_event_));
  PetscCall(log::event("FluidDiagnose", &diagnostics_event_));

  PetscCall(create_fields());
  PetscFunctionReturn(PETSC_SUCCESS);
}

// Everything that lives on the grid's layout, at its initial value.
PetscErrorCode Fluid::create_fields() {
  const grid::Grid &grid = *grid_;
  PetscFunctionBeginUser;
  for (int c = 0; c < 3; ++c) {
    DM dm = grid.face_dm(c);
    PetscCall(DMCreateGlobalVector(dm, &u_[c]));
    PetscCall(DMCreateLocalVector(dm, &u_local_[c]));
    PetscCall(VecDuplicate(u_[c], &rhs_[c]));
    PetscCall(VecDuplicate(u_[c], &rhs_old_[c]));
    PetscCall(PetscObjectSetName(reinterpret_cast<PetscObject>(u_[c]), component_names[c]));
    active_[c] = !grid.flat(c);
    Box owned;
    PetscCall(owned_box(dm, &owned));
    predictor_faces_[c] = projection_faces_[c] = owned;
    if (!active_[c]) {
      predictor_faces_[c].hi = predictor_faces_[c].lo;
      projection_faces_[c].hi = projection_faces_[c].lo;
      continue;
    }
    if (grid.periodic(c)) continue;
    const PetscInt n = grid.cells()[c];
    predictor_faces_[c].lo[c] = std::max<PetscInt>(owned.lo[c], 1);
    predictor_faces_[c].hi[c] = std::min<PetscInt>(owned.hi[c], n);
    projection_faces_[c] = predictor_faces_[c];
    if (grid.boundary(2 * c).free_normal_velocity()) projection_faces_[c].lo[c] = owned.lo[c];
    if (grid.boundary(2 * c + 1).free_normal_velocity()) projection_faces_[c].hi[c] = owned.hi[c];
  }
  DM cell = grid.cell_dm();
  for (Vec *v : {&phi_, &rho_, &mu_, &nu_t_, &mu_eff_, &nu_, &div_, &poisson_rhs_, &eps_,
                 &eps_old_, &drag_})
    PetscCall(DMCreateGlobalVector(cell, v));
  for (Vec *v : {&rho_local_, &mu_local_, &phi_local_, &eps_local_, &div_local_, &drag_local_})
    PetscCall(DMCreateLocalVector(cell, v));
  PetscCall(PetscObjectSetName(reinterpret_cast<PetscObject>(phi_), "pressure"));
  PetscCall(VecSet(rho_, rho0_));
  PetscCall(VecSet(mu_, mu0_));
  PetscCall(VecSet(nu_t_, 0.0));
  PetscCall(VecSet(phi_, 0.0));
  PetscCall(VecSet(eps_, 1.0));
  PetscCall(VecSet(eps_old_, 1.0));
  PetscCall(VecSet(drag_, 0.0));
  for (int c = 0; c < 3; ++c) PetscCall(VecSet(u_[c], 0.0));
  PetscCall(DMDACreateCompatibleDMDA(cell, 3, &vector_dm_));
  PetscCall(DMCreateGlobalVector(vector_dm_, &source_));
  PetscCall(DMCreateLocalVector(vector_dm_, &source_local_));
  PetscCall(VecSet(source_, 0.0));
  PetscCall(pressure_.setup(grid));
  PetscCall(setup_hydrostatic_reference());
  if (implicit_viscous_) {
    PetscCall(viscous_solver_.setup(grid, predictor_faces_));
    for (int c = 0; c < 3; ++c) PetscCall(VecDuplicate(u_[c], &viscous_rhs_[c]));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Fluid::repartition() {
  PetscFunctionBeginUser;
  // Keep the state's vectors (on the old layout) alive while the members are re-created.
  const auto old = checkpoint_fields();
  for (const auto &field : old) PetscCall(PetscObjectReference(reinterpret_cast<PetscObject>(field.second)));
  PetscCall(destroy_fields());
  PetscCall(create_fields());
  const auto fresh = checkpoint_fields();
  for (std::size_t k = 0; k < old.size(); ++k) {
    Vec from = old[k].second;
    PetscCall(parallel::transfer_field(from, fresh[k].second));
    PetscCall(VecDestroy(&from));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Fluid::setup_hydrostatic_reference() {
  using grid::BoundaryType;
  PetscFunctionBeginUser;
  grid::Vec3 reference{};
  for (int d = 0; d < 3; ++d) {
    if (grid_->periodic(d) || gravity_[d] == 0.0) continue;
    const bool open_low = grid_->boundary(2 * d).type == BoundaryType::open;
    const bool open_high = grid_->boundary(2 * d + 1).type == BoundaryType::open;
    bool open_along = false;
    for (int side = 0; side < grid::n_sides; ++side)
      open_along = open_along ||
                   (side / 2 != d && grid_->boundary(side).type == BoundaryType::open);
    if (open_along || (open_low && open_high)) continue;
    const PetscReal low = grid_->origin()[d], high = low + grid_->length()[d];
    reference_gravity_[d] = gravity_[d];
    if (open_low || open_high)
      reference[d] = open_low ? low : high;
    else
      reference[d] = gravity_[d] < 0 ? high : low;
  }
  if (reference_gravity_ == grid::Vec3{0, 0, 0}) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(VecDuplicate(phi_, &phi_reference_));
  PetscCall(set_cell_field(phi_reference_, [&](const grid::Vec3 &x) {
    PetscReal phi = 0.0;
    for (int d = 0; d < 3; ++d) phi += rho0_ * reference_gravity_[d] * (x[d] - reference[d]);
    return phi;
  }));
  PetscFunctionReturn(PETSC_SUCCESS);
}

bool Fluid::variable_density() const {
  PetscReal lo, hi;
  VecMin(rho_, nullptr, &lo);
  VecMax(rho_, nullptr, &hi);
  return hi > lo;
}

PetscErrorCode Fluid::set_velocity(const std::function<PetscReal(int, const grid::Vec3 &)> &f) {
  PetscFunctionBeginUser;
  for (int c = 0; c < 3; ++c) {
    View u;
    Box owned;
    PetscCall(owned_box(grid_->face_dm(c), &owned));
    PetscCall(DMDAVecGetArray(grid_->face_dm(c), u_[c], &u.a));
    for_each(owned, [&](const Index &p) {
      grid::Vec3 x;
      for (int d = 0; d < 3; ++d)
        x[d] = d == c ? grid_->face_position(d, p[d]) : grid_->cell_centre(d, p[d]);
      u(p) = active_[c] ? f(c, x) : 0.0;
    });
    PetscCall(DMDAVecRestoreArray(grid_->face_dm(c), u_[c], &u.a));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Fluid::set_cell_field(Vec field,
                                     const std::function<PetscReal(const grid::Vec3 &)> &f) {
  View a;
  Box cells;
  PetscFunctionBeginUser;
  PetscCall(owned_box(grid_->cell_dm(), &cells));
  PetscCall(DMDAVecGetArray(grid_->cell_dm(), field, &a.a));
  for_each(cells, [&](const Index &q) {
    a(q) = f({grid_->cell_centre(0, q[0]), grid_->cell_centre(1, q[1]),
              grid_->cell_centre(2, q[2])});
  });
  PetscCall(DMDAVecRestoreArray(grid_->cell_dm(), field, &a.a));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Fluid::initialize() {
  PetscFunctionBeginUser;
  PetscCall(VecCopy(mu_, mu_eff_));  // the eddy viscosity joins at the first step
  PetscCall(set_boundary_faces());
  // A unit "time step" turns the projection into the plain Helmholtz-Hodge projection.
  PetscCall(project(1.0, false));
  // The projection potential of the initial field is no pressure: start from the reference.
  if (phi_reference_)
    PetscCall(VecCopy(phi_reference_, phi_));
  else
    PetscCall(VecSet(phi_, 0.0));
  PetscCall(update_diagnostics(0.0));
  initialized_ = true;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Fluid::set_boundary_faces() {
  PetscFunctionBeginUser;
  PetscCall(grid_->set_boundary_faces(u_));
  if (!porous_) PetscFunctionReturn(PETSC_SUCCESS);
  // An inflow gives the superficial velocity: its face (whose eps is the next cell's, the
  // zero-gradient ghost) carries the interstitial U / eps, so the volume flux is U.
  View eps;
  PetscCall(DMDAVecGetArrayRead(grid_->cell_dm(), eps_, &eps.a));
  for (int side = 0; side < grid::n_sides; ++side) {
    const int c = side / 2;
    if (grid_->boundary(side).type != grid::BoundaryType::inflow || !active_[c]) continue;
    const bool high = side % 2 == 1;
    const PetscInt face = high ? grid_->cells()[c] : 0, cell = high ? face - 1 : 0;
    Box owned;
    PetscCall(owned_box(grid_->face_dm(c), &owned));
    if (face < owned.lo[c] || face >= owned.hi[c]) continue;
    owned.lo[c] = face;
    owned.hi[c] = face + 1;
    View u;
    PetscCall(DMDAVecGetArray(grid_->face_dm(c), u_[c], &u.a));
    for_each(owned, [&](const Index &p) {
      Index q = p;
      q[c] = cell;
      u(p) /= eps(q);
    });
    PetscCall(DMDAVecRestoreArray(grid_->face_dm(c), u_[c], &u.a));
  }
  PetscCall(DMDAVecRestoreArrayRead(grid_->cell_dm(), eps_, &eps.a));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Fluid::set_fluid_fraction(Vec eps) {
  BadValue bad;
  PetscFunctionBeginUser;
  PetscCall(find_bad_value(grid_->cell_dm(), eps, [](PetscReal e) { return e > 0 && e <= 1; },
                           &bad));
  PetscCheck(!bad.found, grid_->comm(), PETSC_ERR_USER_INPUT,
             "Fluid::set_fluid_fraction: the fluid fraction must lie in (0, 1], but cell (%" PetscInt_FMT
             ", %" PetscInt_FMT ", %" PetscInt_FMT ") at (%g, %g, %g) m has %g. A cell with no fluid "
             "cannot carry the volume-averaged equations: cap the solid fraction (for example at "
             "random close packing, 0.64) or smooth it over more cells (-coupling_smoothing_length).",
             bad.where[0], bad.where[1], bad.where[2], (double)grid_->cell_centre(0, bad.where[0]),
             (double)grid_->cell_centre(1, bad.where[1]),
             (double)grid_->cell_centre(2, bad.where[2]), (double)bad.value);
  PetscCall(VecCopy(eps, eps_));
  if (!initialized_) PetscCall(VecCopy(eps, eps_old_));
  PetscReal lowest, lowest_old;
  PetscCall(VecMin(eps_, nullptr, &lowest));
  PetscCall(VecMin(eps_old_, nullptr, &lowest_old));
  porous_ = lowest < 1 || lowest_old < 1;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Fluid::set_momentum_exchange(Vec source, Vec coefficient) {
  BadValue bad;
  PetscFunctionBeginUser;
  has_source_ = source != nullptr;
  if (source) {
    PetscCall(find_bad_value(vector_dm_, source, [](PetscReal s) { return std::isfinite(s); },
                             &bad));
    PetscCheck(!bad.found, grid_->comm(), PETSC_ERR_USER_INPUT,
               "Fluid::set_momentum_exchange: the momentum source S is not finite (%g) in "
               "component %" PetscInt_FMT " of cell (%" PetscInt_FMT ", %" PetscInt_FMT ", %" PetscInt_FMT
               "); check the drag on the particles there.",
               (double)bad.value, bad.component, bad.where[0], bad.where[1], bad.where[2]);
    PetscCall(VecCopy(source, source_));
  } else {
    PetscCall(VecSet(source_, 0.0));
  }
  has_drag_ = false;
  if (coefficient) {
    PetscCall(find_bad_value(grid_->cell_dm(), coefficient,
                             [](PetscReal k) { return std::isfinite(k) && k >= 0; }, &bad));
    PetscCheck(!bad.found, grid_->comm(), PETSC_ERR_USER_INPUT,
               "Fluid::set_momentum_exchange: the drag coefficient K must be finite and >= 0 "
               "(kg m^-3 s^-1), but cell (%" PetscInt_FMT ", %" PetscInt_FMT ", %" PetscInt_FMT
               ") has %g.",
               bad.where[0], bad.where[1], bad.where[2], (double)bad.value);
    PetscCall(VecCopy(coefficient, drag_));
    PetscReal largest;
    PetscCall(VecMax(drag_, nullptr, &largest));
    has_drag_ = largest > 0;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Fluid::stable_step(PetscReal *dt, std::string *reason) const {
  PetscFunctionBeginUser;
  PetscReal rate = 0.0, inverse_h2 = 0.0;
  const grid::Vec3 boundary = grid_->boundary_speed();
  for (int d = 0; d < 3; ++d) {
    if (!active_[d]) continue;
    rate += std::max(max_speed_[d], boundary[d]) / grid_->spacing()[d];
    inverse_h2 += 1.0 / (grid_->spacing()[d] * grid_->spacing()[d]);
  }
  const PetscReal advective = rate > 0 ? cfl_target_ / rate : PETSC_MAX_REAL;
  const PetscReal viscous =
      implicit_viscous_ ? PETSC_MAX_REAL : 3.0 / (16.0 * nu_max_ * inverse_h2);
  if (advective <= viscous) {
    *dt = advective;
    *reason = "advective CFL";
  } else {
    *dt = viscous;
    *reason = "viscous";
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Fluid::get_stencil(const grid::Velocity &local, const grid::Velocity &out,
                                  MomentumStencil *s) const {
  PetscFunctionBeginUser;
  for (int c = 0; c < 3; ++c) {
    PetscCall(DMDAVecGetArrayRead(grid_->face_dm(c), local[c], &s->u[c].a));
    PetscCall(DMDAVecGetArray(grid_->face_dm(c), out[c], &s->out[c].a));
  }
  s->faces = predictor_faces_;
  s->h = grid_->spacing();
  s->active = active_;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Fluid::restore_stencil(const grid::Velocity &local, const grid::Velocity &out,
                                      MomentumStencil *s) const {
  PetscFunctionBeginUser;
  for (int c = 0; c < 3; ++c) {
    PetscCall(DMDAVecRestoreArrayRead(grid_->face_dm(c), local[c], &s->u[c].a));
    PetscCall(DMDAVecRestoreArray(grid_->face_dm(c), out[c], &s->out[c].a));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Fluid::compute_rhs() {
  MomentumStencil s;
  View mu, rho;
  DM cell = grid_->cell_dm();
  PetscFunctionBeginUser;
  PetscCall(grid_->velocity_to_local(u_, u_local_));
  // Effective viscosity mu + rho nu_t.
  PetscCall(VecCopy(mu_, mu_eff_));
  if (turbulence_->active()) {
    PetscCall(PetscLogEventBegin(turbulence_event_, 0, 0, 0, 0));
    PetscCall(VecPointwiseDivide(nu_, mu_, rho_));
    PetscCall(turbulence_->eddy_viscosity(*grid_, u_local_, nu_, nu_t_));
    PetscCall(VecPointwiseMult(nu_, rho_, nu_t_));
    PetscCall(VecAXPY(mu_eff_, 1.0, nu_));
    PetscCall(PetscLogEventEnd(turbulence_event_, 0, 0, 0, 0));
  }
  PetscCall(grid_->scalar_to_local(mu_eff_, mu_local_, grid::ScalarBc::zero_gradient));
  PetscCall(grid_->scalar_to_local(rho_, rho_local_, grid::ScalarBc::zero_gradient));
  if (porous_) {
    PetscCall(divergence(u_local_, false, 0.0, div_));
    PetscCall(grid_->scalar_to_local(div_, div_local_, grid::ScalarBc::zero_gradient));
  }
  for (int c = 0; c < 3; ++c) PetscCall(VecSet(rhs_[c], 0.0));
  PetscCall(get_stencil(u_local_, rhs_, &s));
  PetscCall(PetscLogEventBegin(advect_event_, 0, 0, 0, 0));
  advection_->add_momentum_advection(s);
  if (porous_) {
    View div;
    PetscCall(DMDAVecGetArrayRead(cell, div_local_, &div.a));
    add_advective_correction(s, div);
    PetscCall(DMDAVecRestoreArrayRead(cell, div_local_, &div.a));
  }
  PetscCall(PetscLogEventEnd(advect_event_, 0, 0, 0, 0));
  PetscCall(PetscLogEventBegin(viscous_event_, 0, 0, 0, 0));
  PetscCall(DMDAVecGetArrayRead(cell, mu_local_, &mu.a));
  PetscCall(DMDAVecGetArrayRead(cell, rho_local_, &rho.a));
  add_viscous_term(s, mu, rho, implicit_viscous_ ? StressPart::transpose : StressPart::full);
  PetscCall(DMDAVecRestoreArrayRead(cell, rho_local_, &rho.a));
  PetscCall(DMDAVecRestoreArrayRead(cell, mu_local_, &mu.a));
  PetscCall(PetscLogEventEnd(viscous_event_, 0, 0, 0, 0));
  PetscCall(restore_stencil(u_local_, rhs_, &s));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Fluid::face_coefficients(PetscReal dt, bool implicit_drag, FaceCoefficients *f) {
  DM cell = grid_->cell_dm();
  PetscFunctionBeginUser;
  PetscCall(grid_->scalar_to_local(rho_, rho_local_, grid::ScalarBc::zero_gradient));
  PetscCall(grid_->scalar_to_local(eps_, eps_local_, grid::ScalarBc::zero_gradient));
  PetscCall(DMDAVecGetArrayRead(cell, rho_local_, &f->rho.a));
  PetscCall(DMDAVecGetArrayRead(cell, eps_local_, &f->eps.a));
  f->drag.a = nullptr;
  if (implicit_drag && has_drag_) {
    PetscCall(grid_->scalar_to_local(drag_, drag_local_, grid::ScalarBc::zero_gradient));
    PetscCall(DMDAVecGetArrayRead(cell, drag_local_, &f->drag.a));
  }
  f->dt = dt;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Fluid::restore_face_coefficients(FaceCoefficients *f) {
  DM cell = grid_->cell_dm();
  PetscFunctionBeginUser;
  if (f->drag.a) PetscCall(DMDAVecRestoreArrayRead(cell, drag_local_, &f->drag.a));
  PetscCall(DMDAVecRestoreArrayRead(cell, eps_local_, &f->eps.a));
  PetscCall(DMDAVecRestoreArrayRead(cell, rho_local_, &f->rho.a));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Fluid::predict(PetscReal dt) {
  const bool exchange = has_source_ || has_drag_;
  // The face coefficients: for the exchange, the implicit viscous operator, the reference column.
  const bool faces_needed = exchange || implicit_viscous_ || phi_reference_;
  FaceCoefficients face;
  View mu;
  const PetscScalar *const *const *const *S = nullptr;
  PetscFunctionBeginUser;
  // Adams-Bashforth 2 with variable step; Euler on the first step.
  const PetscReal w = step_ > 0 ? dt / dt_prev_ : 0.0;
  const PetscReal a = 1.0 + 0.5 * w, b = -0.5 * w;
  if (faces_needed) PetscCall(face_coefficients(dt, true, &face));
  if (has_source_) {
    PetscCall(DMGlobalToLocalBegin(vector_dm_, source_, INSERT_VALUES, source_local_));
    PetscCall(DMGlobalToLocalEnd(vector_dm_, source_, INSERT_VALUES, source_local_));
    PetscCall(DMDAVecGetArrayDOFRead(vector_dm_, source_local_, &S));
  }
  if (implicit_viscous_) {  // mu_local_ and u_local_ hold mu_eff and u^n from compute_rhs
    PetscCall(DMDAVecGetArrayRead(grid_->cell_dm(), mu_local_, &mu.a));
    PetscCall(viscous_solver_.update({mu_, nu_t_, rho_, eps_, has_drag_ ? drag_ : nullptr, dt},
                                     mu, face));
  }
  for (int c = 0; c < 3; ++c) {
    if (!active_[c]) continue;
    DM dm = grid_->face_dm(c);
    View u, f, f_old, right, u_old;
    PetscCall(DMDAVecGetArray(dm, u_[c], &u.a));
    PetscCall(DMDAVecGetArrayRead(dm, rhs_[c], &f.a));
    PetscCall(DMDAVecGetArrayRead(dm, rhs_old_[c], &f_old.a));
    if (implicit_viscous_) {  // the right-hand side; u on the faces that are not predicted
      PetscCall(VecCopy(u_[c], viscous_rhs_[c]));
      PetscCall(DMDAVecGetArray(dm, viscous_rhs_[c], &right.a));
    }
    const PetscReal g = gravity_[c], g_reference = reference_gravity_[c];
    for_each(predictor_faces_[c], [&](const Index &p) {
      // The reference column's pressure gradient, -rho_0 g_reference / rho_f, joins gravity.
      const PetscReal buoyancy =
          g_reference == 0.0 ? g : g - g_reference * rho0_ / face.mean(face.rho, p, c);
      const PetscReal rate = a * f(p) + b * f_old(p) + buoyancy;
      if (!exchange && !implicit_viscous_) {
        u(p) += dt * rate;
        return;
      }
      // Per unit fluid volume: rho_f (u* - u^n) / dt = rho_f rate + s_f + D_f (u^n - u*)
      // [+ L u], s_f and D_f the half cells' S / eps and K / eps at the face (pressure.hpp).
      const Index m = shifted(p, c, -1);
      const PetscReal rho_f = face.mean(face.rho, p, c);
      const PetscReal source =
          S ? face.per_fluid_volume(S[m[2]][m[1]][m[0]][c], S[p[2]][p[1]][p[0]][c], p, c) : 0.0;
      const PetscReal drag = face.drag_rate(p, c);
      if (implicit_viscous_) {
        right(p) = rho_f * (u(p) + dt * rate) + dt * (source + drag * u(p));
        return;
      }
      u(p) = (rho_f * (u(p) + dt * rate) + dt * (source + drag * u(p))) / (rho_f + dt * drag);
    });
    if (implicit_viscous_) {
      PetscCall(DMDAVecGetArrayRead(dm, u_local_[c], &u_old.a));
      viscous_solver_.add_explicit_part(c, u_old, mu, dt, right);
      PetscCall(DMDAVecRestoreArrayRead(dm, u_local_[c], &u_old.a));
      PetscCall(DMDAVecRestoreArray(dm, viscous_rhs_[c], &right.a));
    }
    PetscCall(DMDAVecRestoreArrayRead(dm, rhs_old_[c], &f_old.a));
    PetscCall(DMDAVecRestoreArrayRead(dm, rhs_[c], &f.a));
    PetscCall(DMDAVecRestoreArray(dm, u_[c], &u.a));
    if (implicit_viscous_) PetscCall(viscous_solver_.solve(c, viscous_rhs_[c], u_[c], step_ + 1));
    std::swap(rhs_[c], rhs_old_[c]);
  }
  if (implicit_viscous_) PetscCall(DMDAVecRestoreArrayRead(grid_->cell_dm(), mu_local_, &mu.a));
  if (has_source_) PetscCall(DMDAVecRestoreArrayDOFRead(vector_dm_, source_local_, &S));
  if (faces_needed) PetscCall(restore_face_coefficients(&face));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Fluid::step(PetscReal dt) {
  PetscFunctionBeginUser;
  PetscCall(compute_rhs());
  PetscCall(predict(dt));
  PetscCall(set_boundary_faces());
  ++step_;
  PetscCall(project(dt, true));
  dt_prev_ = dt;
  if (step_ == debug_nan_step_) {
    PetscMPIInt rank;
    PetscCallMPI(MPI_Comm_rank(grid_->comm(), &rank));
    if (rank == 0) {
      View u;
      PetscCall(DMDAVecGetArray(grid_->face_dm(0), u_[0], &u.a));
      if (!predictor_faces_[0].empty()) u(predictor_faces_[0].lo) = NAN;
      PetscCall(DMDAVecRestoreArray(grid_->face_dm(0), u_[0], &u.a));
    }
  }
  PetscCall(check_finite());
  PetscCall(update_diagnostics(dt));
  if (porous_) {  // eps^{n+1} becomes eps^n of the next step
    PetscReal lowest;
    PetscCall(VecCopy(eps_, eps_old_));
    PetscCall(VecMin(eps_, nullptr, &lowest));
    porous_ = lowest < 1;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Fluid::divergence(const grid::Velocity &local, bool volume_averaged,
                                 PetscReal dt, Vec out) const {
  std::array<View, 3> u;
  View div, eps, eps_old;
  Box cells;
  PetscFunctionBeginUser;
  DM cell = grid_->cell_dm();
  PetscCall(owned_box(cell, &cells));
  for (int c = 0; c < 3; ++c)
    PetscCall(DMDAVecGetArrayRead(grid_->face_dm(c), local[c], &u[c].a));
  if (volume_averaged) {
    PetscCall(grid_->scalar_to_local(eps_, eps_local_, grid::ScalarBc::zero_gradient));
    PetscCall(DMDAVecGetArrayRead(cell, eps_local_, &eps.a));
    PetscCall(DMDAVecGetArrayRead(cell, eps_old_, &eps_old.a));
  }
  PetscCall(DMDAVecGetArray(cell, out, &div.a));
  // The volume flux eps_f u through face p of component d.
  auto flux = [&](int d, const Index &p) {
    return volume_averaged ? 0.5 * (eps(p) + eps(shifted(p, d, -1))) * u[d](p) : u[d](p);
  };
  for_each(cells, [&](const Index &q) {
    PetscReal sum = 0.0;
    for (int d = 0; d < 3; ++d)
      if (active_[d]) sum += (flux(d, shifted(q, d, 1)) - flux(d, q)) / grid_->spacing()[d];
    if (volume_averaged && dt > 0) sum += (eps(q) - eps_old(q)) / dt;
    div(q) = sum;
  });
  PetscCall(DMDAVecRestoreArray(cell, out, &div.a));
  if (volume_averaged) {
    PetscCall(DMDAVecRestoreArrayRead(cell, eps_old_, &eps_old.a));
    PetscCall(DMDAVecRestoreArrayRead(cell, eps_local_, &eps.a));
  }
  for (int c = 0; c < 3; ++c)
    PetscCall(DMDAVecRestoreArrayRead(grid_->face_dm(c), local[c], &u[c].a));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Fluid::project(PetscReal dt, bool implicit_drag) {
  View phi;
  FaceCoefficients face;
  PetscFunctionBeginUser;
  PetscCall(pressure_.update({rho_, eps_, implicit_drag && has_drag_ ? drag_ : nullptr, dt}));
  PetscCall(grid_->velocity_to_local(u_, u_local_));
  PetscCall(divergence(u_local_, porous_, dt, poisson_rhs_));
  PetscCall(VecScale(poisson_rhs_, -1.0 / dt));
  if (phi_reference_) PetscCall(VecAXPY(phi_, -1.0, phi_reference_));  // phi_d
  PetscCall(pressure_.solve(poisson_rhs_, phi_, step_));
  PetscCall(PetscLogEventBegin(project_event_, 0, 0, 0, 0));
  PetscCall(grid_->scalar_to_local(phi_, phi_local_, grid::ScalarBc::pressure));
  PetscCall(face_coefficients(dt, implicit_drag, &face));
  PetscCall(DMDAVecGetArrayRead(grid_->cell_dm(), phi_local_, &phi.a));
  for (int c = 0; c < 3; ++c) {
    if (!active_[c]) continue;
    View u;
    const PetscReal h = grid_->spacing()[c];
    PetscCall(DMDAVecGetArray(grid_->face_dm(c), u_[c], &u.a));
    for_each(projection_faces_[c], [&](const Index &p) {
      u(p) -= dt / face.effective_density(p, c) * (phi(p) - phi(shifted(p, c, -1))) / h;
    });
    PetscCall(DMDAVecRestoreArray(grid_->face_dm(c), u_[c], &u.a));
  }
  PetscCall(DMDAVecRestoreArrayRead(grid_->cell_dm(), phi_local_, &phi.a));
  PetscCall(restore_face_coefficients(&face));
  if (phi_reference_) PetscCall(VecAXPY(phi_, 1.0, phi_reference_));
  PetscCall(PetscLogEventEnd(project_event_, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Fluid::cell_velocity(Vec out) const {
  std::array<View, 3> u;
  View eps;
  PetscScalar ****v;
  Box cells;
  PetscFunctionBeginUser;
  DM cell = grid_->cell_dm();
  PetscCall(grid_->velocity_to_local(u_, u_local_));
  PetscCall(owned_box(cell, &cells));
  for (int c = 0; c < 3; ++c)
    PetscCall(DMDAVecGetArrayRead(grid_->face_dm(c), u_local_[c], &u[c].a));
  if (porous_) {
    PetscCall(grid_->scalar_to_local(eps_, eps_local_, grid::ScalarBc::zero_gradient));
    PetscCall(DMDAVecGetArrayRead(cell, eps_local_, &eps.a));
  }
  PetscCall(DMDAVecGetArrayDOF(vector_dm_, out, &v));
  for_each(cells, [&](const Index &q) {
    for (int c = 0; c < 3; ++c) {
      const Index hi = shifted(q, c, 1);
      v[q[2]][q[1]][q[0]][c] =
          porous_ ? 0.25 *
                        ((eps(shifted(q, c, -1)) + eps(q)) * u[c](q) +
                         (eps(q) + eps(hi)) * u[c](hi)) /
                        eps(q)
                  : 0.5 * (u[c](q) + u[c](hi));
    }
  });
  PetscCall(DMDAVecRestoreArrayDOF(vector_dm_, out, &v));
  if (porous_) PetscCall(DMDAVecRestoreArrayRead(cell, eps_local_, &eps.a));
  for (int c = 0; c < 3; ++c)
    PetscCall(DMDAVecRestoreArrayRead(grid_->face_dm(c), u_local_[c], &u[c].a));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Fluid::update_diagnostics(PetscReal dt) {
  std::array<View, 3> u;
  View rho, eps;
  Box cells;
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(diagnostics_event_, 0, 0, 0, 0));
  PetscCall(grid_->velocity_to_local(u_, u_local_));
  PetscCall(divergence(u_local_, porous_, dt, div_));
  PetscCall(VecNorm(div_, NORM_INFINITY, &divergence_max_));
  PetscReal rate = 0.0;
  for (int c = 0; c < 3; ++c) {
    PetscCall(VecNorm(u_[c], NORM_INFINITY, &max_speed_[c]));
    if (active_[c]) rate += max_speed_[c] / grid_->spacing()[c];
  }
  cfl_ = dt * rate;
  PetscCall(VecPointwiseDivide(nu_, mu_eff_, rho_));
  PetscCall(VecMax(nu_, nullptr, &nu_max_));
  PetscCall(owned_box(grid_->cell_dm(), &cells));
  for (int c = 0; c < 3; ++c)
    PetscCall(DMDAVecGetArrayRead(grid_->face_dm(c), u_local_[c], &u[c].a));
  PetscCall(DMDAVecGetArrayRead(grid_->cell_dm(), rho_, &rho.a));
  PetscCall(DMDAVecGetArrayRead(grid_->cell_dm(), eps_, &eps.a));
  PetscReal energy = 0.0;
  for_each(cells, [&](const Index &q) {
    PetscReal speed2 = 0.0;
    for (int c = 0; c < 3; ++c) {
      const PetscReal uc = 0.5 * (u[c](q) + u[c](shifted(q, c, 1)));
      speed2 += uc * uc;
    }
    energy += 0.5 * rho(q) * speed2 * eps(q);
  });
  PetscCall(DMDAVecRestoreArrayRead(grid_->cell_dm(), eps_, &eps.a));
  PetscCall(DMDAVecRestoreArrayRead(grid_->cell_dm(), rho_, &rho.a));
  for (int c = 0; c < 3; ++c)
    PetscCall(DMDAVecRestoreArrayRead(grid_->face_dm(c), u_local_[c], &u[c].a));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &energy, 1, MPIU_REAL, MPI_SUM, grid_->comm()));
  kinetic_energy_ = energy * grid_->cell_volume();
  PetscCall(PetscLogEventEnd(diagnostics_event_, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Fluid::check_finite() const {
  PetscFunctionBeginUser;
  for (int f = 0; f < 4; ++f) {
    DM dm = f < 3 ? grid_->face_dm(f) : grid_->cell_dm();
    BadValue bad;
    PetscCall(find_bad_value(dm, f < 3 ? u_[f] : phi_,
                             [](PetscReal v) { return std::isfinite(v); }, &bad));
    if (!bad.found) continue;
    grid::Vec3 x;
    for (int d = 0; d < 3; ++d)
      x[d] = d == f ? grid_->face_position(d, bad.where[d]) : grid_->cell_centre(d, bad.where[d]);
    SETERRQ(grid_->comm(), PETSC_ERR_FP,
            "At step %" PetscInt_FMT " the field %s became non-finite (NaN or Inf) at index (%" PetscInt_FMT
            ", %" PetscInt_FMT ", %" PetscInt_FMT ") = (%g, %g, %g) m. The run is stopped; lower -cfl "
            "or -dt_max, or check the boundary conditions there.",
            step_, f < 3 ? component_names[f] : "pressure", bad.where[0], bad.where[1],
            bad.where[2], (double)x[0], (double)x[1], (double)x[2]);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace talus::flow
