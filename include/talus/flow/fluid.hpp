// Incompressible variable-density flow on the staggered grid: a second-order projection
// (fractional-step) method, volume-averaged for unresolved CFD-DEM coupling.
//
// Equations. The locally averaged Navier-Stokes equations of the Couette paper
// (../shared/papers/004, eqs. 3-4), in CFDEM's "model A" (set II of Zhou et al. 2010: the
// pressure gradient and the stress divergence are shared by both phases, -eps grad P and
// eps div tau on the fluid, -V_p grad P on each particle), with fluid fraction eps and the
// interstitial (not superficial) fluid velocity u:
//   d(eps)/dt + div(eps u) = 0,
//   d(eps rho u)/dt + div(eps rho u u) = -eps grad P + eps div(tau) + eps rho g + F_pf.
// Subtracting u times the continuity equation and dividing by eps rho gives what is solved:
//   du/dt + (u . grad) u = -(1/rho) grad P + (1/rho) div(tau) + g + F_pf / (eps rho).
// With eps = 1 and F_pf = 0 these are the plain variable-density equations.
// An inflow side's velocity (-bc_s_velocity, -bc_s_discharge) is SUPERFICIAL: where a bed
// touches the inflow (eps < 1 in the cell next to it) the face takes U / eps, so the liquid
// entering per unit area is U whatever lies there (tests/mpi/flow_porous_test.cpp,
// PlugFlowThroughVaryingFraction).
//
// Momentum exchange (set_momentum_exchange). F_pf = S + K (u^n - u^{n+1}) per unit volume of
// the cell, with the source S (N/m^3) and coefficient K (kg m^-3 s^-1) of
// include/talus/coupling/exchange.hpp: S the exact reaction to the drag impulses the particles
// received over the step, K = sum beta_p / V_cell, both against the interstitial u. At
// u^{n+1} = u^n the fluid gets exactly S; K makes the drag implicit. The projection carries K
// (rho_eff below) so that u^{n+1} is the velocity K acts on: the steady pressure drop through a
// bed is the drag, whatever K dt / rho (a projection blind to K would scale it by 1 / D).
//
// One step from u^n to u^{n+1}, A = -div(u u) + u div(u) (the advective form, added once to
// every registered flux scheme; the correction is left out while eps = 1, where div u = 0),
// V = (1/rho_f) div(tau), w = dt / dt_prev (variable-step Adams-Bashforth 2; Euler first):
//   rho_eff u* = rho_f [u^n + dt ((1 + w/2) (A + V)^n - (w/2) (A + V)^{n-1} + g)]
//                + dt (s_f + D_f u^n)   (so u* = u^n + ... exactly when K = 0),
//   div((eps_f / rho_eff) grad phi) = [div(eps u*) + (eps^{n+1} - eps^n) / dt] / dt,
//   u^{n+1} = u* - dt / rho_eff grad phi,   rho_eff = rho_f + dt D_f,
// with rho_f and eps_f the means of the two cells beside the face, and the exchange per unit
// fluid volume as the half cells beside the face hold it, s_f = mean(S / eps) and
// D_f = eps_f mean(K / eps^2) (FaceCoefficients in pressure.hpp: K / eps and S / eps where eps
// is uniform; at a porosity step, e.g. a bed's surface, the steady pressure drop is then the
// drag of the packing's half cell, Ergun's, not a third of it). Multiplying out,
// rho_f (u^{n+1} - u^n) / dt = rho_f (...) - grad phi + s_f + D_f (u^n - u^{n+1}) holds
// exactly, face by face. With every other term
// explicit the projection commutes with the time integration, so the scheme is second order in
// time for the velocity as well as in space (Brown, Cortez & Minion 2001, J. Comput. Phys. 168,
// 464). phi is the pressure (Pa) including the hydrostatic part, up to a constant when no side
// fixes it. rho and mu are cell fields that may jump (1000:1); tau = mu_eff (grad u + grad u^T)
// with mu_eff = mu + rho nu_t from the turbulence model.
//
// Pressure-fixing sides and gravity. Outflow and open sides fix the pressure on their faces. An
// open side is the atmosphere, phi = 0; an outflow side, with gravity along it, must carry the
// hydrostatic column, or the fluid would be sucked up or pushed down through it. So
// phi = phi_h + phi_d with the reference column of -fluid_rho
//   phi_h = rho_0 sum_d g_d (x_d - x_d^ref),
// over the axes d that are not periodic and along which no open side lies (an open side must see
// a constant phi_h); x_d^ref is the open side's position along d, else the upper end (against
// gravity). The Poisson equation above is solved for phi_d with phi_d = 0 on every pressure-fixing
// side, and the predictor carries g_d (1 - rho_0 / rho_f) instead of g_d for those axes (zero in
// a fluid of density rho_0): exactly the same discrete equations as for phi, except for the
// boundary value. `pressure()` is always phi. Closed boxes carry the reference too (phi_d then
// has the free constant): with -flow_viscous implicit a gravity left in the predictor passes
// through the viscous solve, whose no-slip rows return u* = (rho - dt L)^-1 rho g dt, not
// dt g, and the projection then leaves a pressure off hydrostatic by O(nu dt / h^2) next to
// walls (the Couette bed: nu dt / h^2 = 2.4; the grains' -V grad p came out at a tenth of
// their buoyancy, tests/cases/segregation.cmake, segregation_rest_pressure_gradient).
// Covered by case.channel_discharge (an outflow under gravity) and case.open_channel.
//
// Viscous term (-flow_viscous): `explicit` (default) puts the whole of V in the AB2 terms;
// `implicit` keeps only its transpose part there and takes div(mu_eff grad u_c) Crank-Nicolson
// in one linear system per component, together with K (viscous_solver.hpp, KSP prefix
// viscous_). Explicit stays the default: it keeps every verified case result bit for bit and a
// step costs less; implicit pays where the viscous limit binds: the 64 x 64 cavity at Re 100 to
// t = 3 took 570 steps and 5.2 s CPU implicit against 1311 steps and 7.4 s explicit, and the
// Couette bed (nu = 6e-4 m^2/s on 1.5 mm cells: viscous limit 4e-4 s, advective 9e-3 s) wants
// implicit in its options file.
//
// Step limit (stable_step): advective dt <= cfl / sum_d(max|u_d| / h_d) (boundary speeds
// included); with explicit viscosity also dt <= 3 / (16 nu_max sum_d 1/h_d^2): the AB2 bound
// dt lambda <= 1 on the real axis for the diffusion eigenvalues, whose largest row sum is
// 16/3 / h^2 next to a wall with the quadratic ghost (4 / h^2 inside). Implicit viscosity and K
// set no limit (Crank-Nicolson and backward Euler are A-stable).
//
// Options: -fluid_rho (1000 kg/m^3), -fluid_mu (1e-3 Pa s), -gravity gx,gy,gz (0,0,-9.81 m/s^2),
// -channel_slope S (0: tilts gravity about y by atan S so that +x runs downhill), -cfl (0.5),
// -flow_advection (central), -flow_viscous (explicit), -turbulence_model (laminar),
// -flow_debug_nan_step N (0 = off; a testing hook that writes a NaN into u after step N to show
// the guard stops the run).
// A non-finite velocity or pressure after a step stops the run naming the step, the field and
// the place (tests/cases/flow.cmake: bad_input.flow_nan_stops_run).
// Volume averaging and exchange: tests/mpi/flow_porous_test.cpp.
// Checkpoint (save_checkpoint/load_checkpoint, group /flow of the run's HDF5 checkpoint,
// include/talus/io/checkpoint.hpp): everything the next step reads, so that a continued run is
// bit-identical on the same rank count: u, v, w; the pressure (the Poisson solve's first guess);
// the AB2 right-hand sides of the last step; eps^{n+1} and eps^n; density, viscosity, eddy and
// effective viscosity; the exchange source and coefficient; the step count, the last step (AB2's
// w = dt / dt_prev) and the diagnostics the step limit reads. Fields are stored in PETSc's
// natural order, so a checkpoint continues on any rank count. Matrices and preconditioners are
// rebuilt from these fields. Covered by tests/cases/restart.cmake.
#pragma once
#include <petscviewer.h>

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "talus/flow/advection.hpp"
#include "talus/flow/pressure.hpp"
#include "talus/flow/viscous_solver.hpp"
#include "talus/grid/grid.hpp"
#include "talus/turbulence/model.hpp"

namespace talus::flow {

class Fluid {
 public:
  Fluid() = default;
  Fluid(const Fluid &) = delete;
  Fluid &operator=(const Fluid &) = delete;
  ~Fluid();

  // Reads the options above and creates the fields: rest, uniform -fluid_rho and -fluid_mu.
  PetscErrorCode setup(const grid::Grid &grid);
  // Collective. After the grid re-created its DMDAs with new ownership ranges
  // (Grid::set_ownership_ranges: the load balance of a coupled scene, parallel/balance.hpp):
  // re-creates every field, the pressure and viscous solvers (their matrices are assembled
  // again at the next step) and vector_dm() on the new layout, and moves the state a checkpoint
  // holds (the fields of "Checkpoint" below) over unchanged (parallel::transfer_field); the
  // scratch fields are recomputed by every step. Vecs of the old vector_dm() held elsewhere keep
  // the old layout. Covered by tests/mpi/parallel_balance_test.cpp
  // (FluidRepartition.StepAfterMoveMatchesStepWithout).
  PetscErrorCode repartition();
  // Sets component c on its faces from f(c, x) (initial conditions), or a cell field.
  PetscErrorCode set_velocity(const std::function<PetscReal(int, const grid::Vec3 &)> &f);
  PetscErrorCode set_cell_field(Vec field, const std::function<PetscReal(const grid::Vec3 &)> &f);
  // After the initial state is set: imposes the boundary values, projects the velocity onto
  // divergence-free fields (this also yields the initial pressure) and updates diagnostics.
  PetscErrorCode initialize();

  PetscErrorCode stable_step(PetscReal *dt, std::string *reason) const;
  PetscErrorCode step(PetscReal dt);

  // Fluid volume fraction eps (global Vec on grid.cell_dm(), every value in (0, 1]; anything
  // else is an error naming the cell), copied. Before initialize() it is the initial field
  // (eps^n = eps^{n+1}); afterwards it is eps^{n+1} of the next step, whose change from the
  // last step's value enters continuity as d(eps)/dt. Default: 1 everywhere.
  PetscErrorCode set_fluid_fraction(Vec eps);
  Vec fluid_fraction() const { return eps_; }
  // Momentum exchange with the particles, copied and held until changed: source S (N/m^3,
  // global dof-3 Vec on vector_dm()) and coefficient K >= 0 (kg m^-3 s^-1, global Vec on
  // grid.cell_dm()); the momentum equation gets S + K (u^n - u^{n+1}) per unit volume (above).
  // Either may be nullptr: zero. Default: none.
  PetscErrorCode set_momentum_exchange(Vec source, Vec coefficient);
  Vec momentum_source() const { return source_; }  // S the last step took (zero: none)

  // Collective: writes (reads) the state above into (from) group /flow of the open viewer. A
  // checkpoint without /flow, or of another grid, is refused with a message.
  PetscErrorCode save_checkpoint(PetscViewer hdf5) const;
  PetscErrorCode load_checkpoint(PetscViewer hdf5);
  // Identifies the grid a checkpoint's fields belong to (cells, box, periodic axes).
  std::string checkpoint_signature() const;
  // In memory, for a step taken again with other exchange fields (the iterated smoothed drag,
  // include/talus/coupling/smoothed_implicit_drag.hpp): keep_state copies what a checkpoint
  // holds (src/flow/fluid_state.cpp); restore_state puts it back, so the next step() is the
  // step from the kept state. Collective.
  PetscErrorCode keep_state();
  PetscErrorCode restore_state();

  const grid::Grid &grid() const { return *grid_; }
  const grid::Velocity &velocity() const { return u_; }  // global, one Vec per face DMDA
  Vec pressure() const { return phi_; }
  Vec density() const { return rho_; }         // set it (then the Poisson matrix is rebuilt)
  Vec viscosity() const { return mu_; }        // molecular dynamic viscosity (Pa s)
  Vec eddy_viscosity() const { return nu_t_; } // kinematic (m^2/s)
  const grid::Vec3 &gravity() const { return gravity_; }
  bool variable_density() const;

  // Cell-centred interstitial velocity into a global Vec of vector_dm() (dof 3): the mean of
  // the two faces' volume fluxes over the cell's fluid fraction, (eps_f u_f + eps_f' u_f') /
  // (2 eps_c), the plain mean of the two faces where eps is uniform. So a cell's velocity
  // carries the flux continuity gives it: in a bed's surface cell the mean of the faces would
  // read (1 + eps / eps_f) / 2 ~ 0.78 of the liquid's speed in the packing, and the grains there
  // would feel that much of their drag (tests/mpi/flow_porous_test.cpp, PorousStep*).
  PetscErrorCode cell_velocity(Vec out) const;
  DM vector_dm() const { return vector_dm_; }

  // Diagnostics of the last step.
  PetscReal cfl() const { return cfl_; }
  // Largest continuity residual |div(eps u) + d(eps)/dt| (1/s; |div u| while eps = 1).
  PetscReal divergence_max() const { return divergence_max_; }
  PetscReal kinetic_energy() const { return kinetic_energy_; }  // J, of the fluid: eps rho u^2/2
  PetscInt poisson_iterations() const { return pressure_.iterations(); }
  // Iterations of the implicit viscous solves of the last step, summed over components (0 when
  // explicit).
  PetscInt viscous_iterations() const { return viscous_solver_.iterations(); }
  bool implicit_viscosity() const { return implicit_viscous_; }
  PetscInt steps() const { return step_; }

 private:
  PetscErrorCode read_options();
  PetscErrorCode create_fields();   // every Vec, DM and solver on the grid's layout
  PetscErrorCode destroy_fields();  // ... and their destruction
  // The boundary faces (Grid::set_boundary_faces), with an inflow's velocity made superficial.
  PetscErrorCode set_boundary_faces();
  PetscErrorCode compute_rhs();  // F^n into rhs_
  PetscErrorCode predict(PetscReal dt);  // u^n -> u* (AB2, gravity, exchange)
  // Projects u_ with step dt; `implicit_drag` includes K in rho_eff (not in initialize()).
  PetscErrorCode project(PetscReal dt, bool implicit_drag);
  // Per cell, div(u), or with `volume_averaged` the continuity residual
  // div(eps u) + (eps - eps_old) / dt (dt = 0: without the eps term).
  PetscErrorCode divergence(const grid::Velocity &local, bool volume_averaged, PetscReal dt,
                            Vec out) const;
  PetscErrorCode setup_hydrostatic_reference();
  PetscErrorCode face_coefficients(PetscReal dt, bool implicit_drag, FaceCoefficients *f);
  PetscErrorCode restore_face_coefficients(FaceCoefficients *f);
  PetscErrorCode update_diagnostics(PetscReal dt);
  PetscErrorCode check_finite() const;
  // The checkpointed fields with their dataset names, in the order they are stored (an array:
  // keep_state and restore_state list them every fluid take, without allocating).
  using CheckpointFields = std::array<std::pair<const char *, Vec>, 15>;
  CheckpointFields checkpoint_fields() const;
  PetscErrorCode get_stencil(const grid::Velocity &local, const grid::Velocity &out,
                             MomentumStencil *s) const;
  PetscErrorCode restore_stencil(const grid::Velocity &local, const grid::Velocity &out,
                                 MomentumStencil *s) const;

  const grid::Grid *grid_ = nullptr;
  std::unique_ptr<AdvectionScheme> advection_;
  std::unique_ptr<turbulence::Model> turbulence_;
  PressureSolver pressure_;
  ViscousSolver viscous_solver_;  // set up with -flow_viscous implicit only

  grid::Velocity u_{}, u_local_{}, rhs_{}, rhs_old_{}, viscous_rhs_{};
  Vec phi_ = nullptr, rho_ = nullptr, mu_ = nullptr, nu_t_ = nullptr, mu_eff_ = nullptr;
  Vec nu_ = nullptr, div_ = nullptr, poisson_rhs_ = nullptr;
  Vec rho_local_ = nullptr, mu_local_ = nullptr, phi_local_ = nullptr;
  // Volume averaging: eps^{n+1}, eps^n; exchange source (vector_dm_) and coefficient.
  Vec eps_ = nullptr, eps_old_ = nullptr, eps_local_ = nullptr, div_local_ = nullptr;
  Vec source_ = nullptr, source_local_ = nullptr, drag_ = nullptr, drag_local_ = nullptr;
  // The hydrostatic reference phi_h (nullptr: none) and the gravity it carries per axis.
  Vec phi_reference_ = nullptr;
  grid::Vec3 reference_gravity_{0, 0, 0};
  bool porous_ = false;       // eps differs from 1 somewhere, now or in the last step
  bool has_source_ = false, has_drag_ = false;
  bool initialized_ = false;
  DM vector_dm_ = nullptr;
  // Faces each component updates in the predictor (interior faces) and in the projection
  // (interior faces plus the boundary faces of outflow and open sides).
  std::array<Box, 3> predictor_faces_{}, projection_faces_{};
  std::array<bool, 3> active_{};

  PetscReal rho0_ = 1000.0, mu0_ = 1e-3, cfl_target_ = 0.5, channel_slope_ = 0.0;
  grid::Vec3 gravity_{0, 0, -9.81};
  std::string advection_name_ = "central", turbulence_name_ = "laminar";
  std::string viscous_name_ = "explicit";
  bool implicit_viscous_ = false;
  PetscInt debug_nan_step_ = 0;

  PetscInt step_ = 0;
  PetscReal dt_prev_ = 0.0;
  grid::Vec3 max_speed_{};
  PetscReal nu_max_ = 0.0;
  PetscReal cfl_ = 0.0, divergence_max_ = 0.0, kinetic_energy_ = 0.0;
  // keep_state: copies of checkpoint_fields() in their order, and the counters.
  struct KeptState {
    KeptState() = default;
    KeptState(const KeptState &) = delete;
    KeptState &operator=(const KeptState &) = delete;
    ~KeptState();
    std::array<Vec, std::tuple_size_v<CheckpointFields>> fields{};  // none before keep_state
    PetscInt step = 0;
    PetscReal dt_prev = 0.0;
    bool porous = false, has_source = false, has_drag = false;
  } kept_;
  PetscLogEvent advect_event_ = 0, viscous_event_ = 0, project_event_ = 0, turbulence_event_ = 0,
                diagnostics_event_ = 0;
};

}  // namespace talus::flow
