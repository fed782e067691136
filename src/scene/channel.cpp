// Plane channel flow along x (scene `channel`): the verification scene of the boundary
// conditions. The cross-stream axis a is whichever of y, z is not periodic (the other one is
// periodic, usually one flat cell); its low side is a no-slip wall, its high side a wall
// (closed channel), or slip or open (a shear-free top: an open channel of depth H).
// Along x the flow is either
//  - periodic, driven by the body force g_x (-gravity, or -channel_slope S, which tilts gravity
//    so that g_x = |g| sin(atan S)) and by the walls' x velocities (-bc_*_velocity); the steady
//    solution, with eta = distance from the low wall, H = L_a and U_lo, U_hi the wall speeds:
//      closed:      u = g_x / (2 nu) eta (H - eta) + U_lo + (U_hi - U_lo) eta / H,
//      shear-free:  u = g_x / (2 nu) eta (2 H - eta) + U_lo;
//  - or fed through -bc_xmin inflow (a velocity, or a discharge Q over a depth) and leaving
//    through -bc_xmax outflow; far enough downstream (the entrance disturbance decays like
//    exp(-4.2 x / H) in creeping flow) the flow is fully developed with the inflow's mean speed
//    U = u_in or Q / (L_y L_z) whatever g_x is:
//      closed:      u = c 6 U eta (H - eta) / H^2,
//      shear-free:  u = c 3/2 U (2 eta / H - eta^2 / H^2),
//    where c makes the discrete flux, the midpoint sum of u over the cell centres, equal the
//    inflow's: the scheme conserves that sum exactly, and the midpoint rule overestimates the
//    integral of these parabolas by h^2 / (2 H^2) and h^2 / (8 H^2) (so c = 0.99225 and 0.99805
//    on 8 cells: the difference from the continuous profile is second order, as it must be).
// Every profile is quadratic, which the second-order stencil with the quadratic wall ghost and
// the mirror ghost of a shear-free side reproduces to round-off. With an open top and periodic x
// the pressure is the hydrostatic column phi = rho g_a (eta - H) (phi = 0 at the open side).
// The fluid starts at rest; at the end the scene writes channel_profile.csv (eta, u, u_exact)
// on the last cell column before the outflow (or x = x0 when periodic), and for an open top
// channel_pressure.csv (eta, p, p_exact); tests/verification/flow_exact_check.cpp checks them.
// Cases: cases/poiseuille, cases/couette, cases/open-channel, cases/channel-inflow,
// cases/channel-discharge.
#include <cmath>

#include "talus/io/csv.hpp"
#include "talus/scene/fluid_box.hpp"

namespace talus::scene {

namespace {

using grid::BoundaryType;

class Channel final : public FluidBox {
 protected:
  PetscErrorCode initial_state() override {
    PetscFunctionBeginUser;
    PetscCheck(grid_.periodic(1) != grid_.periodic(2), grid_.comm(), PETSC_ERR_USER_INPUT,
               "Scene channel needs exactly one of the y and z axes periodic (the other is the "
               "cross-stream axis with a wall at its low side); here y is %s and z is %s.",
               grid_.periodic(1) ? "periodic" : "not periodic",
               grid_.periodic(2) ? "periodic" : "not periodic");
    cross_ = grid_.periodic(1) ? 2 : 1;
    const char *axis = cross_ == 1 ? "y" : "z";
    const BoundaryType low = grid_.boundary(2 * cross_).type;
    const BoundaryType high = grid_.boundary(2 * cross_ + 1).type;
    PetscCheck(low == BoundaryType::wall, grid_.comm(), PETSC_ERR_USER_INPUT,
               "Scene channel needs -bc_%smin wall, not %s.", axis, grid::to_string(low));
    PetscCheck(high == BoundaryType::wall || high == BoundaryType::slip ||
                   high == BoundaryType::open,
               grid_.comm(), PETSC_ERR_USER_INPUT,
               "Scene channel needs -bc_%smax wall, slip or open, not %s.", axis,
               grid::to_string(high));
    shear_free_top_ = high != BoundaryType::wall;
    fed_ = !grid_.periodic(0);
    PetscCheck(!fed_ || (grid_.boundary(0).type == BoundaryType::inflow &&
                         grid_.boundary(1).type == BoundaryType::outflow),
               grid_.comm(), PETSC_ERR_USER_INPUT,
               "Scene channel needs -bc_xmin/-bc_xmax either both periodic or inflow and "
               "outflow; here they are %s and %s.",
               grid::to_string(grid_.boundary(0).type), grid::to_string(grid_.boundary(1).type));
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  PetscErrorCode finish_case(PetscReal) override {
    std::vector<PetscReal> u, eta, exact;
    PetscReal mu, rho;
    PetscFunctionBeginUser;
    PetscCall(VecMax(fluid_.viscosity(), nullptr, &mu));
    PetscCall(VecMax(fluid_.density(), nullptr, &rho));
    const PetscReal nu = mu / rho, H = grid_.length()[cross_];
    const PetscInt column = fed_ ? grid_.cells()[0] - 1 : 0;
    PetscCall(line_values(grid_.face_dm(0), fluid_.velocity()[0], cross_, {column, 0, 0}, &u));
    for (PetscInt j = 0; j < grid_.cells()[cross_]; ++j) {
      eta.push_back(grid_.cell_centre(cross_, j) - grid_.origin()[cross_]);
      exact.push_back(exact_velocity(eta.back(), H, nu));
    }
    if (fed_) {
      PetscReal midpoint_flux = 0.0;
      for (PetscReal v : exact) midpoint_flux += v * grid_.spacing()[cross_];
      const PetscReal c = mean_inflow_speed() * H / midpoint_flux;
      for (PetscReal &v : exact) v *= c;
    }
    PetscReal worst = 0.0, scale = 0.0;
    for (std::size_t j = 0; j < exact.size(); ++j) {
      worst = std::max(worst, std::abs(u[j] - exact[j]));
      scale = std::max(scale, std::abs(exact[j]));
    }
    PetscCall(io::write_csv(grid_.comm(), ctx_.output_dir + "/channel_profile.csv",
                            {"eta", "u", "u_exact"}, {eta, u, exact}));
    PetscCall(PetscPrintf(grid_.comm(),
                          "Channel: largest |u - u_exact| = %.3e m/s (%.3e of max |u_exact|)\n",
                          (double)worst, (double)(worst / scale)));
    if (grid_.boundary(2 * cross_ + 1).type == BoundaryType::open && !fed_)
      PetscCall(write_hydrostatic(rho, H));
    PetscFunctionReturn(PETSC_SUCCESS);
  }

 private:
  PetscReal exact_velocity(PetscReal eta, PetscReal H, PetscReal nu) const {
    if (fed_) {
      const PetscReal U = mean_inflow_speed(), s = eta / H;
      return shear_free_top_ ? 1.5 * U * (2.0 * s - s * s) : 6.0 * U * s * (1.0 - s);
    }
    const PetscReal g = fluid_.gravity()[0];
    const PetscReal lo = grid_.boundary(2 * cross_).velocity[0];
    if (shear_free_top_) return g / (2.0 * nu) * eta * (2.0 * H - eta) + lo;
    const PetscReal hi = grid_.boundary(2 * cross_ + 1).velocity[0];
    return g / (2.0 * nu) * eta * (H - eta) + lo + (hi - lo) * eta / H;
  }

  PetscReal mean_inflow_speed() const {
    const grid::Boundary &in = grid_.boundary(0);
    if (in.depth == 0.0) return in.velocity[0];
    return in.discharge / (grid_.length()[1] * grid_.length()[2]);
  }

  PetscErrorCode write_hydrostatic(PetscReal rho, PetscReal H) {
    std::vector<PetscReal> p, eta, exact;
    PetscFunctionBeginUser;
    PetscCall(line_values(grid_.cell_dm(), fluid_.pressure(), cross_, {0, 0, 0}, &p));
    const PetscReal g = fluid_.gravity()[cross_];
    for (PetscInt j = 0; j < grid_.cells()[cross_]; ++j) {
      eta.push_back(grid_.cell_centre(cross_, j) - grid_.origin()[cross_]);
      exact.push_back(rho * g * (eta.back() - H));
    }
    PetscCall(io::write_csv(grid_.comm(), ctx_.output_dir + "/channel_pressure.csv",
                            {"eta", "p", "p_exact"}, {eta, p, exact}));
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  int cross_ = 1;
  bool shear_free_top_ = false, fed_ = false;
};

}  // namespace

std::unique_ptr<Scene> make_channel() { return std::make_unique<Channel>(); }

}  // namespace talus::scene
