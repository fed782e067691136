// The parallel side of a DEM step (see include/talus/parallel/dem_exchange.hpp).
#include "talus/parallel/dem_exchange.hpp"

#include "talus/core/options.hpp"
#include "talus/dem/system.hpp"

namespace talus::parallel {

PetscErrorCode DemExchange::setup(const Decomposition &decomposition, PetscReal skin) {
  PetscFunctionBeginUser;
  decomposition_ = &decomposition;
  PetscCheck(skin >= 0, decomposition.comm(), PETSC_ERR_ARG_OUTOFRANGE, "The neighbour skin must be >= 0");
  skin_ = skin;
  PetscOptionsBegin(decomposition.comm(), "", "DEM halo", "");
  PetscCall(opt::real(PetscOptionsObject, "-dem_halo_kernel_width",
                      "Extra width of the DEM halo for the coupling kernel (m)", kernel_width_,
                      &kernel_width_, opt::NonNegative));
  PetscOptionsEnd();
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode DemExchange::any_rank(bool local, bool *global) const {
  int l = local ? 1 : 0, g = 0;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Allreduce(&l, &g, 1, MPI_INT, MPI_MAX, decomposition_->comm()));
  *global = g != 0;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode DemExchange::rebuild(dem::ParticleStore &store, BodyAttachment *history, PetscInt step) {
  MigrationStats m;
  PetscFunctionBeginUser;
  store.clear_ghosts();
  PetscCall(migrate(*decomposition_, store, history, step, &m));
  PetscCall(halo_cutoff(decomposition_->comm(), store, skin_, kernel_width_, &stats_.cutoff));
  PetscCall(halo_.build(*decomposition_, store, stats_.cutoff));
  ++stats_.rebuilds;
  stats_.migrated += m.sent;
  stats_.bytes_sent += m.bytes_sent + halo_.stats().build_bytes;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode DemExchange::refresh(dem::ParticleStore &store) {
  PetscFunctionBeginUser;
  PetscCall(halo_.update(store));
  ++stats_.refreshes;
  stats_.bytes_sent += halo_.stats().update_bytes;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode DemExchange::reverse_sum(dem::ParticleStore &store) {
  PetscFunctionBeginUser;
  PetscCall(halo_.reverse_sum(store));
  stats_.bytes_sent += halo_.stats().reverse_bytes;
  PetscFunctionReturn(PETSC_SUCCESS);
}

void connect(dem::DemSystem &system, DemExchange &exchange, RebuildHooks hooks) {
  auto after_drift = [&system, &exchange, hooks](bool rebuild) -> PetscErrorCode {
    PetscFunctionBeginUser;
    if (rebuild) {
      exchange.set_skin(system.skin());
      PetscCall(exchange.rebuild(system.particles(), &system.contact_history(),
                                 exchange.stats().rebuilds + exchange.stats().refreshes));
      if (hooks.after) PetscCall(hooks.after());
    } else {
      PetscCall(exchange.refresh(system.particles()));
    }
    PetscFunctionReturn(PETSC_SUCCESS);
  };
  auto after_forces = [&system, &exchange]() -> PetscErrorCode { return exchange.reverse_sum(system.particles()); };
  system.set_exchange(after_drift, after_forces, hooks.before);
}

PetscErrorCode initial_rebuild(dem::DemSystem &system, DemExchange &exchange, PetscInt step) {
  dem::StepLimitInfo limit;
  PetscFunctionBeginUser;
  PetscCall(system.stable_step(&limit));
  exchange.set_skin(system.skin());
  PetscCall(exchange.rebuild(system.particles(), &system.contact_history(), step));
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace talus::parallel
