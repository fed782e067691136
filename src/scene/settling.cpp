// Scene `settling`: one sphere released at rest in a quiescent liquid, two-way coupled through
// the unresolved coupling (CoupledBox): its speed along gravity approaches the terminal velocity
// of the chosen drag law, for -drag_model schiller_naumann the Schiller-Naumann one,
//   (rho_p - rho_f) g pi d^3 / 6 = 1/2 C_D(Re) rho_f (pi d^2 / 4) u_t^2,
//   C_D = 24 / Re (1 + 0.15 Re^0.687)                (centrifuge paper 003, eq. 21)
// (drag/correlations.hpp). The liquid feels the sphere's drag and its displaced volume; cells
// much larger than the sphere keep the velocity the sphere induces in its own cell small.
//
// Options: -settling_diameter d (m, default 1e-4), -settling_position x,y,z (m; default the
// centre of the box in x and y, 3/4 of its height in z). Material and density: -coupled_material
// and the DEM material options.
// Time-series columns (after CoupledBox's): settling_speed (m/s, the sphere velocity along
// gravity), reynolds (rho_f d |v| / mu).
// Output: settling.csv (diameter, density, fluid_density, viscosity, speed, reference,
// relative_error, reynolds, response_time) and a RESULT line.
// Cases: cases/verification/settling/*.opts. Tests: tests/cases/coupling.cmake with
// tests/verification/coupling_check.cpp.
#include <cmath>

#include "talus/core/options.hpp"
#include "talus/drag/correlations.hpp"
#include "talus/io/csv.hpp"
#include "talus/scene/coupled_box.hpp"

namespace talus::scene {

namespace {

class SettlingScene final : public CoupledBox {
 protected:
  PetscErrorCode setup_case() override {
    const auto &o = grid_.origin(), &l = grid_.length();
    grid::Vec3 position{o[0] + 0.5 * l[0], o[1] + 0.5 * l[1], o[2] + 0.75 * l[2]};
    PetscFunctionBeginUser;
    PetscOptionsBegin(ctx_.comm, "", "Settling sphere", "");
    PetscCall(opt::real(PetscOptionsObject, "-settling_diameter", "Sphere diameter (m)",
                        diameter_, &diameter_, opt::Positive));
    PetscCall(opt::real_list(PetscOptionsObject, "-settling_position",
                             "Release point x,y,z (m)", position, position));
    PetscOptionsEnd();
    for (int d = 0; d < 3; ++d)
      PetscCheck(position[d] > o[d] && position[d] < o[d] + l[d], ctx_.comm, PETSC_ERR_USER_INPUT,
                 "-settling_position %g,%g,%g lies outside the fluid box; give a point inside "
                 "-domain_origin + -domain_length",
                 (double)position[0], (double)position[1], (double)position[2]);
    dem::NewBody b;
    b.diameter = diameter_;
    b.position = dem::Vec3(position[0], position[1], position[2]);
    PetscCall(place_body(b));
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  std::vector<std::string> case_columns() const override { return {"settling_speed", "reynolds"}; }

  PetscErrorCode case_values(std::vector<PetscReal> *values) override {
    PetscFunctionBeginUser;
    const dem::Vec3 g = dem_.gravity();
    PetscReal v[2] = {0, 0};  // speed along gravity, speed
    const auto &b = dem_.particles().bodies();
    for (PetscInt i = 0; i < dem_.particles().owned_bodies(); ++i) {
      v[0] += b.velocity[i].dot(g) / g.norm();
      v[1] += b.velocity[i].norm();
      density_ = b.mass[i] / drag::sphere_volume(b.diameter[i]);
    }
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, v, 2, MPIU_REAL, MPI_SUM, ctx_.comm));
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &density_, 1, MPIU_REAL, MPI_MAX, ctx_.comm));
    speed_ = v[0];
    *values = {v[0], fluid_density() * diameter_ * v[1] / fluid_viscosity()};
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  PetscErrorCode finish_case(PetscReal) override {
    PetscReal reference, reynolds;
    PetscFunctionBeginUser;
    const PetscReal g = dem_.gravity().norm(), rho_f = fluid_density(), mu = fluid_viscosity();
    PetscCall(drag::schiller_naumann_terminal_velocity(density_, rho_f, mu, diameter_, g,
                                                       &reference, &reynolds));
    const PetscReal error = speed_ / reference - 1;
    const PetscReal tau = density_ * diameter_ * diameter_ / (18 * mu);
    PetscCall(io::write_csv(ctx_.comm, ctx_.output_dir + "/settling.csv",
                            {"diameter", "density", "fluid_density", "viscosity", "speed",
                             "reference", "relative_error", "reynolds", "response_time"},
                            {{diameter_}, {density_}, {rho_f}, {mu}, {speed_}, {reference},
                             {error}, {reynolds}, {tau}}));
    PetscCall(PetscPrintf(ctx_.comm,
                          "RESULT settling d=%g Re=%.4g speed=%.6g Schiller-Naumann=%.6g "
                          "relative_error=%.3e\n",
                          (double)diameter_, (double)reynolds, (double)speed_, (double)reference,
                          (double)error));
    PetscFunctionReturn(PETSC_SUCCESS);
  }

 private:
  PetscReal diameter_ = 1e-4, density_ = 0.0, speed_ = 0.0;
};

}  // namespace

std::unique_ptr<Scene> make_settling() { return std::make_unique<SettlingScene>(); }

}  // namespace talus::scene
