// DEM contact-time step limit for the driver (see include/talus/scene/dem_step_limit.hpp).
#include "talus/scene/dem_step_limit.hpp"

namespace talus::scene {

PetscErrorCode dem_step_limit(dem::DemSystem &dem, StepLimit *limit) {
  dem::StepLimitInfo info;
  PetscFunctionBeginUser;
  PetscCall(dem.stable_step(&info));
  limit->dt = info.dt;
  // Name the limit that binds and the option that overrides it.
  limit->reason = info.reason();
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace talus::scene
