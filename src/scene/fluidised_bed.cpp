// Scene `fluidised_bed`: spheres poured into a liquid column (CoupledBox) through whose floor
// liquid flows up at the superficial velocity U (the inflow velocity). Below the minimum
// fluidisation velocity the bed rests on the floor and its pressure drop grows with U (Ergun);
// above it the drag carries the bed and the pressure drop equals the bed's submerged weight per
// unit area,
//   W / A = sum_p m_p (1 - rho_f / rho_p) |g| / A.
// The minimum fluidisation velocity is measured the way experiments do: the fixed-bed pressure
// drops of two runs below it fitted by a U + b U^2 (Ergun's form), intersected with W / A; the
// check compares it with Wen & Yu (1966): Re_mf = sqrt(33.7^2 + 0.0408 Ar) - 33.7
// (drag/correlations.hpp).
//
// The column: the liquid enters through the bottom side (inflow) into a plenum of
// -fluidised_bed_floor_layers cell layers of clear liquid, then passes the distributor, a DEM
// floor (plane wall) that holds the bed but not the liquid, as in an experiment; the superficial
// velocity is then the inflow velocity whatever the bed does. x and y are periodic, a DEM lid at
// the top (outflow) keeps the bodies in.
// The bed pressure drop: the mean pressure of the plenum's top layer minus that of layer
// -fluidised_bed_probe_layer (above the bed) minus the liquid's hydrostatic difference
// rho_f |g| dz (no drag acts outside the bed), averaged in time from -fluidised_bed_average_from
// to the end. Bodies come from the insertion options (-dem_insert_box above the floor,
// -dem_insert_count, -dem_size_diameters).
//
// Options: -fluidised_bed_floor_layers n (default 2), -fluidised_bed_probe_layer k (default the
// top cell layer), -fluidised_bed_average_from t (s, default 0: the whole run).
// Time-series columns (after CoupledBox's): pressure_drop (Pa), weight_per_area (Pa),
// bed_height (m, highest sphere top).
// Output: fluidised_bed.csv (superficial_velocity, pressure_drop, weight_per_area, ratio,
// bed_height, diameter, density, fluid_density, viscosity) and a RESULT line.
// Cases: cases/verification/fluidised-bed/fluidised_bed.opts. Tests: tests/cases/coupling.cmake
// with tests/verification/coupling_check.cpp.
#include <algorithm>
#include <cmath>

#include "talus/core/options.hpp"
#include "talus/io/csv.hpp"
#include "talus/scene/coupled_box.hpp"

namespace talus::scene {

namespace {

class FluidisedBedScene final : public CoupledBox {
 protected:
  PetscErrorCode setup_case() override {
    PetscFunctionBeginUser;
    probe_ = grid_.cells()[2] - 1;
    PetscOptionsBegin(ctx_.comm, "", "Fluidised bed", "");
    PetscCall(opt::integer(PetscOptionsObject, "-fluidised_bed_floor_layers",
                           "Cell layers of clear liquid below the DEM floor (the plenum)", floor_,
                           &floor_, 1));
    PetscCall(opt::integer(PetscOptionsObject, "-fluidised_bed_probe_layer",
                           "Cell layer above the bed where the pressure drop ends", probe_, &probe_,
                           2));
    PetscCall(opt::real(PetscOptionsObject, "-fluidised_bed_average_from",
                        "Start of the time average of the pressure drop (s)", average_from_,
                        &average_from_, opt::NonNegative));
    PetscOptionsEnd();
    PetscCheck(floor_ < probe_ && probe_ < grid_.cells()[2], ctx_.comm, PETSC_ERR_USER_INPUT,
               "-fluidised_bed_probe_layer %" PetscInt_FMT " must be a cell layer above the "
               "plenum (-fluidised_bed_floor_layers %" PetscInt_FMT "): use %" PetscInt_FMT
               " .. %" PetscInt_FMT,
               probe_, floor_, floor_ + 1, grid_.cells()[2] - 1);
    PetscCheck(grid_.periodic(0) && grid_.periodic(1) &&
                   grid_.boundary(4).type == grid::BoundaryType::inflow,
               ctx_.comm, PETSC_ERR_USER_INPUT,
               "The fluidised bed needs periodic x and y sides and an inflow floor "
               "(-bc_zmin inflow -bc_zmin_velocity 0,0,U)");
    // The distributor replaces the box's DEM wall on the inflow side.
    auto &walls = dem_.walls();
    const auto at_inflow = std::find_if(walls.begin(), walls.end(),
                                        [](const auto &w) { return w->name() == "zmin"; });
    PetscCheck(at_inflow != walls.end(), ctx_.comm, PETSC_ERR_USER_INPUT,
               "The fluidised bed puts its DEM floor above the plenum: keep -coupled_box_walls on");
    const int material = (*at_inflow)->material();
    walls.erase(at_inflow);
    const dem::Vec3 floor(0, 0, grid_.origin()[2] + floor_ * grid_.spacing()[2]);
    walls.push_back(dem::make_plane_wall("distributor", material, floor, dem::Vec3::UnitZ()));
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  std::vector<std::string> case_columns() const override {
    return {"pressure_drop", "weight_per_area", "bed_height"};
  }

  PetscErrorCode case_values(std::vector<PetscReal> *values) override {
    PetscReal pp, pt;
    PetscFunctionBeginUser;
    const PetscReal h = grid_.spacing()[2], g = dem_.gravity().norm(), rho_f = fluid_density();
    PetscCall(layer_mean_pressure(2, floor_ - 1, &pp));
    PetscCall(layer_mean_pressure(2, probe_, &pt));
    const PetscReal drop = pp - pt - rho_f * g * (probe_ - floor_ + 1) * h;
    const auto &b = dem_.particles().bodies();
    const auto &s = dem_.particles().spheres();
    PetscReal sums[4] = {0, 0, 0, 0};  // submerged weight, mass, volume-weighted d, volume
    PetscReal top = PETSC_MIN_REAL;
    for (PetscInt i = 0; i < dem_.particles().owned_bodies(); ++i) {
      const PetscReal volume = drag::sphere_volume(b.diameter[i]);
      sums[0] += (b.mass[i] - rho_f * volume) * g;
      sums[1] += b.mass[i];
      sums[2] += volume * b.diameter[i];
      sums[3] += volume;
    }
    for (PetscInt i = 0; i < dem_.particles().owned_spheres(); ++i)
      top = std::max(top, s.position[i].z() + s.radius[i]);
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, sums, 4, MPIU_REAL, MPI_SUM, ctx_.comm));
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &top, 1, MPIU_REAL, MPI_MAX, ctx_.comm));
    const auto &l = grid_.length();
    const PetscReal weight = sums[0] / (l[0] * l[1]);
    diameter_ = sums[3] > 0 ? sums[2] / sums[3] : 0.0;
    density_ = sums[3] > 0 ? sums[1] / sums[3] : 0.0;
    *values = {drop, weight, top};
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  PetscErrorCode after_step(PetscReal t) override {
    PetscFunctionBeginUser;
    if (t < average_from_) PetscFunctionReturn(PETSC_SUCCESS);
    std::vector<PetscReal> values;
    PetscCall(case_values(&values));
    for (int k = 0; k < 3; ++k) sum_[k] += values[k];
    ++samples_;
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  PetscErrorCode finish_case(PetscReal) override {
    PetscFunctionBeginUser;
    PetscCheck(samples_ > 0, ctx_.comm, PETSC_ERR_USER_INPUT,
               "-fluidised_bed_average_from %g s lies after the end of the run: nothing was "
               "averaged; give a time before -t_final",
               (double)average_from_);
    const PetscReal U = grid_.boundary(4).velocity[2];
    const PetscReal drop = sum_[0] / samples_, weight = sum_[1] / samples_,
                    height = sum_[2] / samples_;
    PetscCall(io::write_csv(ctx_.comm, ctx_.output_dir + "/fluidised_bed.csv",
                            {"superficial_velocity", "pressure_drop", "weight_per_area", "ratio",
                             "bed_height", "diameter", "density", "fluid_density", "viscosity"},
                            {{U}, {drop}, {weight}, {drop / weight}, {height}, {diameter_},
                             {density_}, {fluid_density()}, {fluid_viscosity()}}));
    PetscCall(PetscPrintf(ctx_.comm,
                          "RESULT fluidised_bed U=%g pressure_drop=%.6g weight_per_area=%.6g "
                          "ratio=%.4f bed_height=%.4g\n",
                          (double)U, (double)drop, (double)weight, (double)(drop / weight),
                          (double)height));
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  // The running averages, for checkpoints.
  std::vector<PetscReal> case_counters() const override {
    return {static_cast<PetscReal>(samples_), sum_[0], sum_[1], sum_[2]};
  }
  PetscErrorCode restore_case_counters(std::span<const PetscReal> c) override {
    samples_ = static_cast<PetscInt>(c[0]);
    for (int k = 0; k < 3; ++k) sum_[k] = c[1 + k];
    return PETSC_SUCCESS;
  }

 private:
  PetscInt floor_ = 2, probe_ = 0, samples_ = 0;
  PetscReal average_from_ = 0.0, diameter_ = 0.0, density_ = 0.0;
  PetscReal sum_[3] = {0, 0, 0};
};

}  // namespace

std::unique_ptr<Scene> make_fluidised_bed() { return std::make_unique<FluidisedBedScene>(); }

}  // namespace talus::scene
