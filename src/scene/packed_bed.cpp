// Scene `packed_bed`: liquid flowing up through a fixed bed of frozen spheres (CoupledBox), the
// check of the volume-averaged flow and drag against the Ergun equation (centrifuge paper 003,
// eq. 17; Ergun 1952):
//   dp/L = 150 (1-eps)^2 mu U / (eps^3 d^2) + 1.75 (1-eps) rho_f U^2 / (eps^3 d),
// U the superficial velocity (the inflow velocity), eps the bed porosity, d the sphere diameter.
// With a drag law whose dense branch is Ergun's (-drag_model gidaspow, eps < 0.8) the steady
// VANS momentum balance 0 = -eps dp/dz + K (0 - U/eps) gives exactly this pressure gradient, so
// the case tests the fluid fraction, the interstitial velocity, the exchange and the implicit
// drag in the projection together.
//
// The bed: the cell layers [k0, k1) along z are filled with frozen spheres on a lattice of n^3
// spheres per cell (every sphere inside its cell, so the fluid fraction is uniform and equal to
// the porosity asked for), diameter d = (6 (1 - eps) / (pi n^3))^(1/3) h for cubic cells of edge
// h. A porosity below 1 - pi/6 = 0.476 would make neighbours overlap and is refused.
// The pressure gradient is measured between the mean pressures of layers k0 + 2 and k1 - 3,
// away from the bed's ends, where eps jumps.
//
// Options: -packed_bed_layers k0,k1 (default the middle half of the z cells), -packed_bed_porosity
// eps (default 0.5), -packed_bed_spheres_per_cell n (per axis, default 2). The flow: -bc_zmin
// inflow -bc_zmin_velocity 0,0,U -bc_zmax outflow, x and y periodic, -gravity 0,0,0.
// The grains' pressure-gradient force (-coupling_buoyancy pressure_gradient, the default) at the
// end of the run, per unit solid volume (Pa/m, the sign of pressure_gradient): sum_p F_pres,z /
// sum_p V_p over the whole bed (grains_gradient) and over the grains of its two end layers, the
// cells next to clear liquid (end_grains_gradient). Both should be the packing's gradient: the
// liquid's pressure force on the bed is its solid volume times it (Ergun's drop per length).
// Time-series column (after CoupledBox's): pressure_gradient (Pa/m).
// Output: packed_bed.csv (superficial_velocity, porosity, diameter, reynolds, pressure_gradient,
// ergun, relative_error, grains_gradient, end_grains_gradient) and a RESULT line.
// Cases: cases/verification/packed-bed/*.opts. Tests: tests/cases/coupling.cmake with
// tests/verification/coupling_check.cpp.
#include <cmath>
#include <vector>

#include "talus/core/options.hpp"
#include "talus/drag/correlations.hpp"
#include "talus/io/csv.hpp"
#include "talus/scene/coupled_box.hpp"

namespace talus::scene {

namespace {

class PackedBedScene final : public CoupledBox {
 protected:
  PetscErrorCode setup_case() override {
    const auto &n = grid_.cells();
    const auto &h = grid_.spacing();
    const PetscInt defaults[2] = {n[2] / 4, n[2] - n[2] / 4};
    PetscInt layers[2];
    PetscFunctionBeginUser;
    PetscOptionsBegin(ctx_.comm, "", "Packed bed", "");
    PetscCall(opt::integer_list(PetscOptionsObject, "-packed_bed_layers",
                                "Cell layers k0,k1 along z holding the bed, [k0, k1)", defaults,
                                layers, 0));
    PetscCall(opt::real(PetscOptionsObject, "-packed_bed_porosity", "Bed porosity", porosity_,
                        &porosity_, opt::Range{0.0, 1.0, false, false}));
    PetscCall(opt::integer(PetscOptionsObject, "-packed_bed_spheres_per_cell",
                           "Spheres per cell along each axis", per_cell_, &per_cell_, 1));
    PetscOptionsEnd();
    PetscCheck( layers[1] <= n[2] && layers[1] - layers[0] >= 6,
               ctx_.comm, PETSC_ERR_USER_INPUT,
               "-packed_bed_layers %" PetscInt_FMT ",%" PetscInt_FMT " must give two cell layers "
               "k0,k1 with 0 <= k0, k1 <= %" PetscInt_FMT " (the z cells) and at least 6 layers "
               "of bed",
               layers[0], layers[1], n[2]);
    PetscCheck(porosity_ >= 1 - PETSC_PI / 6, ctx_.comm, PETSC_ERR_USER_INPUT,
               "-packed_bed_porosity %g is below 1 - pi/6 = %.4f, where the spheres of a cubic "
               "lattice would overlap; choose a porosity in [%.4f, 1)",
               (double)porosity_, 1 - PETSC_PI / 6, 1 - PETSC_PI / 6);
    PetscCheck(std::abs(h[0] - h[2]) < 1e-9 * h[2] && std::abs(h[1] - h[2]) < 1e-9 * h[2] &&
                   grid_.periodic(0) && grid_.periodic(1),
               ctx_.comm, PETSC_ERR_USER_INPUT,
               "The packed bed needs cubic cells (-domain_length / -grid_cells equal on all axes) "
               "and periodic x and y sides (-bc_xmin periodic -bc_xmax periodic -bc_ymin periodic "
               "-bc_ymax periodic)");
    k0_ = layers[0];
    k1_ = layers[1];
    const PetscReal k = static_cast<PetscReal>(per_cell_);
    diameter_ = std::cbrt(6 * (1 - porosity_) / (PETSC_PI * k * k * k)) * h[0];
    const auto &o = grid_.origin();
    const PetscReal pitch = h[0] / k;
    dem::NewBody b;
    b.diameter = diameter_;
    b.flags = dem::kFrozen;
    for (PetscInt kz = k0_ * per_cell_; kz < k1_ * per_cell_; ++kz)
      for (PetscInt jy = 0; jy < n[1] * per_cell_; ++jy)
        for (PetscInt ix = 0; ix < n[0] * per_cell_; ++ix) {
          b.position = dem::Vec3(o[0] + (ix + 0.5) * pitch, o[1] + (jy + 0.5) * pitch,
                                 o[2] + (kz + 0.5) * pitch);
          PetscCall(place_body(b));
        }
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  std::vector<std::string> case_columns() const override { return {"pressure_gradient"}; }

  PetscErrorCode case_values(std::vector<PetscReal> *values) override {
    std::vector<PetscReal> p;
    PetscFunctionBeginUser;
    const PetscInt ka = k0_ + 2, kb = k1_ - 3;
    PetscCall(layer_means(fluid_.pressure(), 2, &p));
    gradient_ = (p[ka] - p[kb]) / ((kb - ka) * grid_.spacing()[2]);
    *values = {gradient_};
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  PetscErrorCode finish_case(PetscReal) override {
    PetscFunctionBeginUser;
    const PetscReal U = grid_.boundary(4).velocity[2], rho = fluid_density(),
                    mu = fluid_viscosity();
    const PetscReal ergun = drag::ergun_pressure_gradient(porosity_, diameter_, mu, rho, U);
    const PetscReal error = gradient_ / ergun - 1, re = rho * diameter_ * U / mu;
    PetscReal grains = 0.0, end_grains = 0.0;
    PetscCall(grains_gradients(&grains, &end_grains));
    PetscCall(io::write_csv(
        ctx_.comm, ctx_.output_dir + "/packed_bed.csv",
        {"superficial_velocity", "porosity", "diameter", "reynolds", "pressure_gradient", "ergun",
         "relative_error", "grains_gradient", "end_grains_gradient"},
        {{U},
         {porosity_},
         {diameter_},
         {re},
         {gradient_},
         {ergun},
         {error},
         {grains},
         {end_grains}}));
    PetscCall(PetscPrintf(ctx_.comm,
                          "RESULT packed_bed U=%g eps=%g d=%g Re=%.4g dp/dz=%.6g Ergun=%.6g "
                          "relative_error=%.3e grains=%.6g end_grains=%.6g\n",
                          (double)U, (double)porosity_, (double)diameter_, (double)re,
                          (double)gradient_, (double)ergun, (double)error, (double)grains,
                          (double)end_grains));
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  // The grains' pressure-gradient force per solid volume, whole bed and end layers (above).
  PetscErrorCode grains_gradients(PetscReal *grains, PetscReal *end_grains) {
    coupling::SphereView view;
    PetscFunctionBeginUser;
    PetscCall(sphere_view(&view));
    const auto force = coupling_.pressure_force();
    PetscCheck(force.size() == view.size(), ctx_.comm, PETSC_ERR_ORDER,
               "packed_bed: %zu pressure forces for %zu spheres", force.size(), view.size());
    // Force and solid volume, whole bed then end layers.
    PetscReal sums[4] = {0, 0, 0, 0};
    const PetscReal z0 = grid_.origin()[2], h = grid_.spacing()[2];
    for (std::size_t p = 0; p < view.size(); ++p) {
      const PetscInt k = static_cast<PetscInt>(std::floor((view.position[p][2] - z0) / h));
      const PetscReal r = view.radius[p], volume = 4.0 / 3.0 * PETSC_PI * r * r * r;
      sums[0] += force[p][2];
      sums[1] += volume;
      if (k == k0_ || k == k1_ - 1) sums[2] += force[p][2], sums[3] += volume;
    }
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, sums, 4, MPIU_REAL, MPI_SUM, ctx_.comm));
    *grains = sums[0] / sums[1];
    *end_grains = sums[2] / sums[3];
    PetscFunctionReturn(PETSC_SUCCESS);
  }

 private:
  PetscReal porosity_ = 0.5, diameter_ = 0.0, gradient_ = 0.0;
  PetscInt per_cell_ = 2, k0_ = 0, k1_ = 0;
};

}  // namespace

std::unique_ptr<Scene> make_packed_bed() { return std::make_unique<PackedBedScene>(); }

}  // namespace talus::scene
