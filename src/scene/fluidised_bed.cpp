// Scene `fluidised_bed`: spheres poured into a liquid column (CoupledBox) through whose floor
// liquid flows up at the superficial velocity U (the inflow velocity). Below the minimum
// fluidisation velocity the bed rests on the floor and its pressure drop grows with U (Ergun);
// above it the drag carries the bed and the pressure drop equals the bed's submerged weight per
// unit area,
//   W / A = sum_p m_p (1 - rho_f / rho_p) |g| / A.
// The minimum fluidisation velocity is measured from two runs below it, as experiments with
// pressure taps in the bed do: the in-bed pressure gradient over the bed's submerged weight per
// volume (below), fitted by a U + b U^2 (Ergun's form), where it reaches 1; the check compares
// it with Wen & Yu (1966): Re_mf = sqrt(33.7^2 + 0.0408 Ar) - 33.7 (drag/correlations.hpp),
// and with Ergun at the bed's own porosity. The whole-bed drop intersected with W / A gives it
// too, less well resolved (below).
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
// The in-bed measurement: the same time-mean pressure, less its hydrostatic part, between the
// centres of two cell layers k0 < k1 inside the bed (-fluidised_bed_bed_layers), over their
// distance, and the bed's own porosity there, the mean of the layers' fluid fractions weighted
// as the faces between the two centres see them (1/2, 1, ..., 1, 1/2). The bed's fluidisation
// condition there is this gradient reaching the submerged weight per volume
// (1 - eps) (rho_p - rho_f) |g|. It leaves out the bed's two ends, where the fluid fraction
// jumps from the packing's to 1 within a cell: the face between a packed and a clear cell
// carries the drag of the half cell of packing it holds (include/talus/flow/pressure.hpp,
// FaceCoefficients), but the distributor's layer packs looser (eps 0.40 against 0.38) and the
// partly filled top cell spreads its grains over the cell. Measured (U = 2.4 mm/s,
// cases/verification/fluidised-bed): the whole-bed drop is 0.944 of the in-bed gradient times
// the packing's height (solid volume over the in-bed solid fraction), 2.15 Pa short of 38.7;
// 0.856 (5.3 Pa short) while the face took the mean of the cells' fluid fraction and drag
// coefficient, which carried (eps / eps_face)^2 ~ 0.3 of that half cell's drag.
//
// Options: -fluidised_bed_floor_layers n (default 2), -fluidised_bed_probe_layer k (default the
// top cell layer), -fluidised_bed_bed_layers k0,k1 (default n+1,n+5; their centres must lie
// inside the bed: checked at the end against the highest sphere top),
// -fluidised_bed_average_from t (s, default 0: the whole run).
// Time-series columns (after CoupledBox's): pressure_drop (Pa), weight_per_area (Pa),
// bed_height (m, highest sphere top).
// Output: fluidised_bed.csv (superficial_velocity, pressure_drop, weight_per_area, ratio,
// bed_height, bed_porosity, bed_pressure_gradient (Pa/m), bed_ratio (the gradient over the
// submerged weight per volume (1 - eps) (rho_p - rho_f) |g|), diameter, density, fluid_density,
// viscosity), fluidised_bed_profile.csv (per cell layer: z, fluid_fraction, drag_pressure (the
// time-mean pressure less its hydrostatic part, relative to the probe layer)) and a RESULT
// line.
// Cases: cases/verification/fluidised-bed/fluidised_bed.opts (and tall.opts after it).
// Tests: tests/cases/coupling.cmake with tests/verification/coupling_check.cpp.
#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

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
    const PetscInt defaults[2] = {floor_ + 1, floor_ + 5};
    PetscCall(opt::integer_list(PetscOptionsObject, "-fluidised_bed_bed_layers",
                                "Cell layers k0,k1 inside the bed between whose centres the in-bed "
                                "pressure gradient and porosity are measured",
                                defaults, bed_layers_, 0));
    PetscCall(opt::real(PetscOptionsObject, "-fluidised_bed_average_from",
                        "Start of the time average of the pressure drop (s)", average_from_,
                        &average_from_, opt::NonNegative));
    PetscOptionsEnd();
    PetscCheck(floor_ < probe_ && probe_ < grid_.cells()[2], ctx_.comm, PETSC_ERR_USER_INPUT,
               "-fluidised_bed_probe_layer %" PetscInt_FMT " must be a cell layer above the "
               "plenum (-fluidised_bed_floor_layers %" PetscInt_FMT "): use %" PetscInt_FMT
               " .. %" PetscInt_FMT,
               probe_, floor_, floor_ + 1, grid_.cells()[2] - 1);
    PetscCheck(floor_ <= bed_layers_[0] && bed_layers_[0] < bed_layers_[1] &&
                   bed_layers_[1] < probe_,
               ctx_.comm, PETSC_ERR_USER_INPUT,
               "-fluidised_bed_bed_layers %" PetscInt_FMT ",%" PetscInt_FMT " must be two cell "
               "layers k0 < k1 between the distributor (layer %" PetscInt_FMT ") and the probe "
               "layer %" PetscInt_FMT ": use %" PetscInt_FMT " <= k0 < k1 < %" PetscInt_FMT,
               bed_layers_[0], bed_layers_[1], floor_, probe_, floor_, probe_);
    fluid_fraction_sum_.assign(grid_.cells()[2], 0.0);
    pressure_sum_.assign(grid_.cells()[2], 0.0);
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

  // The pressure of each layer k less the liquid's hydrostatic difference to the probe layer:
  // what the drag carries between k and the probe layer.
  std::vector<PetscReal> drag_pressure(std::span<const PetscReal> p) const {
    const PetscReal h = grid_.spacing()[2], g = dem_.gravity().norm(), rho_f = fluid_density();
    std::vector<PetscReal> excess(p.size());
    for (std::size_t k = 0; k < p.size(); ++k)
      excess[k] = p[k] - p[probe_] - rho_f * g * (probe_ - static_cast<PetscReal>(k)) * h;
    return excess;
  }

  PetscErrorCode case_values(std::vector<PetscReal> *values) override {
    std::vector<PetscReal> p;
    PetscFunctionBeginUser;
    const PetscReal g = dem_.gravity().norm(), rho_f = fluid_density();
    PetscCall(layer_means(fluid_.pressure(), 2, &p));
    const PetscReal drop = drag_pressure(p)[floor_ - 1];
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
    std::vector<PetscReal> values, p, eps;
    PetscCall(case_values(&values));
    for (int k = 0; k < 3; ++k) sum_[k] += values[k];
    PetscCall(layer_means(fluid_.pressure(), 2, &p));
    PetscCall(layer_means(fluid_fraction_, 2, &eps));
    for (std::size_t k = 0; k < p.size(); ++k) {
      pressure_sum_[k] += p[k];
      fluid_fraction_sum_[k] += eps[k];
    }
    ++samples_;
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  PetscErrorCode finish_case(PetscReal) override {
    PetscFunctionBeginUser;
    PetscCheck(samples_ > 0, ctx_.comm, PETSC_ERR_USER_INPUT,
               "-fluidised_bed_average_from %g s lies after the end of the run: nothing was "
               "averaged; give a time before -t_final",
               (double)average_from_);
    const PetscReal U = grid_.boundary(4).velocity[2], h = grid_.spacing()[2];
    const PetscReal drop = sum_[0] / samples_, weight = sum_[1] / samples_,
                    height = sum_[2] / samples_;
    const PetscInt k0 = bed_layers_[0], k1 = bed_layers_[1];
    const PetscReal z0 = grid_.origin()[2];
    // Without spheres the highest sphere top is the reduction's identity, -PETSC_MAX_REAL.
    PetscCheck(height > z0, ctx_.comm, PETSC_ERR_USER_INPUT,
               "No sphere was in the column while the pressure drop was averaged (from "
               "-fluidised_bed_average_from %g s to the end): insert the bed before that time",
               (double)average_from_);
    PetscCheck(height >= z0 + (k1 + 1) * h, ctx_.comm, PETSC_ERR_USER_INPUT,
               "-fluidised_bed_bed_layers %" PetscInt_FMT ",%" PetscInt_FMT " reach above the bed "
               "(highest sphere top %g m, layer %" PetscInt_FMT " ends at %g m): choose layers "
               "below %" PetscInt_FMT,
               k0, k1, (double)height, k1, (double)(z0 + (k1 + 1) * h),
               static_cast<PetscInt>((height - z0) / h));
    std::vector<PetscReal> p(pressure_sum_.size()), eps(p.size()), z(p.size());
    for (std::size_t k = 0; k < p.size(); ++k) {
      p[k] = pressure_sum_[k] / samples_;
      eps[k] = fluid_fraction_sum_[k] / samples_;
      z[k] = z0 + (static_cast<PetscReal>(k) + 0.5) * h;
    }
    const std::vector<PetscReal> excess = drag_pressure(p);
    PetscReal porosity = 0.5 * (eps[k0] + eps[k1]);
    for (PetscInt k = k0 + 1; k < k1; ++k) porosity += eps[k];
    porosity /= k1 - k0;
    PetscCheck(porosity < 1, ctx_.comm, PETSC_ERR_USER_INPUT,
               "-fluidised_bed_bed_layers %" PetscInt_FMT ",%" PetscInt_FMT " held no bodies: "
               "choose layers inside the bed",
               k0, k1);
    const PetscReal gradient = (excess[k0] - excess[k1]) / ((k1 - k0) * h);
    const PetscReal bed_ratio =
        gradient / ((1 - porosity) * (density_ - fluid_density()) * dem_.gravity().norm());
    PetscCall(io::write_csv(ctx_.comm, ctx_.output_dir + "/fluidised_bed.csv",
                            {"superficial_velocity", "pressure_drop", "weight_per_area", "ratio",
                             "bed_height", "bed_porosity", "bed_pressure_gradient", "bed_ratio",
                             "diameter", "density", "fluid_density", "viscosity"},
                            {{U}, {drop}, {weight}, {drop / weight}, {height}, {porosity},
                             {gradient}, {bed_ratio}, {diameter_}, {density_}, {fluid_density()},
                             {fluid_viscosity()}}));
    PetscCall(io::write_csv(ctx_.comm, ctx_.output_dir + "/fluidised_bed_profile.csv",
                            {"z", "fluid_fraction", "drag_pressure"}, {z, eps, excess}));
    PetscCall(PetscPrintf(ctx_.comm,
                          "RESULT fluidised_bed U=%g pressure_drop=%.6g weight_per_area=%.6g "
                          "ratio=%.4f bed_height=%.4g bed_porosity=%.4f bed_gradient=%.6g "
                          "bed_ratio=%.4f\n",
                          (double)U, (double)drop, (double)weight, (double)(drop / weight),
                          (double)height, (double)porosity, (double)gradient, (double)bed_ratio));
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  // The running averages, for checkpoints: samples, the three sums, then the layers' pressure
  // and fluid-fraction sums.
  std::vector<PetscReal> case_counters() const override {
    std::vector<PetscReal> c{static_cast<PetscReal>(samples_), sum_[0], sum_[1], sum_[2]};
    c.insert(c.end(), pressure_sum_.begin(), pressure_sum_.end());
    c.insert(c.end(), fluid_fraction_sum_.begin(), fluid_fraction_sum_.end());
    return c;
  }
  PetscErrorCode restore_case_counters(std::span<const PetscReal> c) override {
    const std::size_t layers = pressure_sum_.size();
    samples_ = static_cast<PetscInt>(c[0]);
    for (int k = 0; k < 3; ++k) sum_[k] = c[1 + k];
    const auto p = c.subspan(4, layers), eps = c.subspan(4 + layers, layers);
    pressure_sum_.assign(p.begin(), p.end());
    fluid_fraction_sum_.assign(eps.begin(), eps.end());
    return PETSC_SUCCESS;
  }

 private:
  PetscInt floor_ = 2, probe_ = 0, samples_ = 0;
  PetscInt bed_layers_[2] = {0, 0};
  std::vector<PetscReal> pressure_sum_, fluid_fraction_sum_;  // per z layer, over the samples
  PetscReal average_from_ = 0.0, diameter_ = 0.0, density_ = 0.0;
  PetscReal sum_[3] = {0, 0, 0};
};

}  // namespace

std::unique_ptr<Scene> make_fluidised_bed() { return std::make_unique<FluidisedBedScene>(); }

}  // namespace talus::scene
