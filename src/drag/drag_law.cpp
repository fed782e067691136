// What every drag law shares (include/talus/drag/drag_law.hpp): the registry filled from
// drag_list.def, -drag_model, and the one place where the slip Reynolds number is turned into the
// law's own and the law's published form into beta_p per particle.
//
// Options: -drag_model NAME (default di_felice: valid from dilute to packed and the best match
// to the experiment in the Couette paper, Sec. 3.1).
// Covered by tests/unit/drag_laws_test.cpp.
#include "talus/drag/drag_law.hpp"

#include <cmath>

#include "talus/core/log.hpp"
#include "talus/core/options.hpp"

namespace talus::drag {

#define TALUS_DRAG TALUS_MODEL
#define TALUS_REGISTRY_LIST "drag/drag_list.def"
#define TALUS_REGISTRY_INTERFACE DragLaw
#define TALUS_REGISTRY_TYPE DragRegistry
#define TALUS_REGISTRY_ACCESSOR drag_laws
#define TALUS_REGISTRY_FAMILY "drag law"
#define TALUS_REGISTRY_FACTORY make_
#include "talus/core/registry_definition.inc"
#undef TALUS_DRAG

PetscErrorCode create_drag_law_from_options(MPI_Comm comm, std::unique_ptr<DragLaw> *law,
                                            std::string *name) {
  std::string chosen;
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, "", "Drag law of the unresolved coupling", "");
  PetscCall(opt::choice(PetscOptionsObject, "-drag_model",
                        "Drag law giving the force on each particle from the slip velocity",
                        drag_laws().names(), "di_felice", &chosen));
  PetscOptionsEnd();
  PetscCall(drag_laws().create(comm, chosen, law));
  PetscCall((*law)->set_from_options(comm));
  if (name) *name = chosen;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode DragLaw::particle_coefficients(const DragInput &in,
                                              std::span<PetscReal> beta) const {
  PetscLogEvent event;
  const std::size_t n = in.size();
  PetscFunctionBeginUser;
  PetscCall(log::event("CplDrag", &event));
  PetscCall(PetscLogEventBegin(event, 0, 0, 0, 0));
  PetscCheck(in.fluid_fraction.size() == n && in.diameter.size() == n &&
                 in.fluid_density.size() == n && in.fluid_viscosity.size() == n && beta.size() == n,
             PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ,
             "Drag law batch: every input array and the output must have one entry per particle");
  const bool superficial = reynolds_basis() == ReynoldsBasis::superficial;
  for (std::size_t i = 0; i < n; ++i) {
    const PetscReal eps = in.fluid_fraction[i], re = in.reynolds[i];
    PetscCheck(eps > 0 && eps <= 1, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
               "Drag law: particle %zu of the batch sees fluid fraction %g, outside (0, 1]; the "
               "fluid-fraction field is wrong there (particles larger than the averaging volume "
               "need a larger -coupling_smoothing_length or coarser cells)",
               i, (double)eps);
    PetscCheck(re >= 0 && std::isfinite(re), PETSC_COMM_SELF, PETSC_ERR_FP,
               "Drag law: particle %zu of the batch has Reynolds number %g (slip velocity not "
               "finite or negative)",
               i, (double)re);
    PetscCheck(in.diameter[i] > 0 && in.fluid_density[i] > 0 && in.fluid_viscosity[i] > 0,
               PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
               "Drag law: particle %zu of the batch has diameter %g, fluid density %g, viscosity "
               "%g; all must be positive",
               i, (double)in.diameter[i], (double)in.fluid_density[i],
               (double)in.fluid_viscosity[i]);
    beta[i] = superficial ? eps * re : re;
  }
  DragInput native = in;
  native.reynolds = beta;
  evaluate(native, beta);
  if (coefficient_form() == CoefficientForm::per_particle_volume)
    for (std::size_t i = 0; i < n; ++i) beta[i] *= sphere_volume(in.diameter[i]);
  PetscCall(PetscLogEventEnd(event, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace talus::drag
