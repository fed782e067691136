// The parallel side of one DEM step, in three calls, for the DEM system's step loop
// (DemSystem::step, through connect()):
//
//   kick; drift bodies; store.update_owned_spheres();
//   if (rebuild)      // global decision, carried by the step-limit reduction (system.hpp)
//     exchange.rebuild(store, history, step);   // migrate + new halo; the list rebuilds
//   else exchange.refresh(store);                 // ghosts follow their owners
//   contact pass over pairs with parallel::computes_contact(...);
//   exchange.reverse_sum(store);                  // ghost forces home
//   kick;
//
// The halo cutoff is re-derived at each rebuild from the largest body (halo.hpp), the skin
// of the neighbour list (the DEM's global skin, set with set_skin before each rebuild) and
// the coupling kernel width. Statistics (ghosts, bytes sent per step, migrations) feed the
// progress line and the benchmark.
//
// Options:
//   -dem_halo_kernel_width w   extra halo width for the coupling kernel (m), >= 0, default 0
// Covered by tests/mpi/parallel_dem_exchange_test.cpp.
#pragma once
#include <functional>

#include "talus/parallel/body_attachment.hpp"
#include "talus/parallel/decomposition.hpp"
#include "talus/parallel/halo.hpp"
#include "talus/parallel/migration.hpp"

namespace talus::dem {
class DemSystem;
}

namespace talus::parallel {

struct ExchangeStats {
  PetscInt rebuilds = 0, refreshes = 0;
  PetscInt64 migrated = 0;          // bodies this rank sent in all migrations
  PetscInt64 bytes_sent = 0;        // by this rank, all calls so far
  PetscReal cutoff = 0.0;
};

class DemExchange {
 public:
  // `decomposition` must outlive this object. `skin` is the neighbour-list skin (m).
  PetscErrorCode setup(const Decomposition &decomposition, PetscReal skin = 0.0);
  // The neighbour-list skin the next rebuild's cutoff covers (m, >= 0, the same on every rank).
  void set_skin(PetscReal skin) { skin_ = skin; }
  PetscReal skin() const { return skin_; }
  // Collective: true on every rank when `local` is true on some rank.
  PetscErrorCode any_rank(bool local, bool *global) const;
  // Collective: clears ghosts, migrates (with `history`, null on every rank or on none), and
  // builds the halo.
  PetscErrorCode rebuild(dem::ParticleStore &store, BodyAttachment *history, PetscInt step);
  PetscErrorCode refresh(dem::ParticleStore &store);
  PetscErrorCode reverse_sum(dem::ParticleStore &store);

  const Halo &halo() const { return halo_; }
  const ExchangeStats &stats() const { return stats_; }

 private:
  const Decomposition *decomposition_ = nullptr;
  PetscReal skin_ = 0.0, kernel_width_ = 0.0;
  Halo halo_;
  ExchangeStats stats_;
};

// Installs the two exchange hooks of a DEM system (DemSystem::set_exchange): after the drift,
// a rebuild when the system decided one (migration with the system's contact history, new
// halo with the system's current skin; the list then rebuilds because the store layout
// changed), else a refresh; after every contact pass, the reverse sum. `exchange` must outlive
// the system's steps. Optional hooks run just before and just after a rebuild (it reorders the
// store): a coupling deposits its per-sphere state before and samples it again after. `before`
// runs ahead of the system's spatial sort too (DemSystem::set_exchange), which reorders the
// store on rebuild steps before the migration: run after it, a coupling would deposit each
// sphere's impulse at another sphere's place.
struct RebuildHooks {
  std::function<PetscErrorCode()> before, after;
};
void connect(dem::DemSystem &system, DemExchange &exchange, RebuildHooks hooks = {});
// Collective: the first halo of a system (after the initial insertion or a restart): the
// system's step limit (which makes its global skin known), then a rebuild with that skin.
PetscErrorCode initial_rebuild(dem::DemSystem &system, DemExchange &exchange, PetscInt step);

}  // namespace talus::parallel
