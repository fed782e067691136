// Outlets, transport rate per size class, and the checks that no body is lost (see
// include/talus/dem/removal.hpp). Tests: tests/unit/removal_test.cpp.
#include "talus/dem/removal.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "talus/core/log.hpp"
#include "talus/core/options.hpp"

namespace talus::dem {

PetscErrorCode Removal::setup(MPI_Comm comm, const SizeDistribution &sizes, const Box &domain,
                              const std::string &output_dir) {
  std::vector<PetscReal> boxes;
  PetscFunctionBeginUser;
  comm_ = comm;
  domain_ = domain;
  PetscOptionsBegin(comm, "", "DEM outlets and transport rate", "");
  PetscCall(opt::real_vector(PetscOptionsObject, "-dem_outlet_boxes",
                             "Outlet boxes x0,y0,z0,x1,y1,z1[,...] (m): bodies whose centre enters "
                             "one are removed and counted",
                             {}, &boxes));
  PetscCall(opt::real(PetscOptionsObject, "-dem_transport_interval",
                      "Time between rows of transport.csv (s)", interval_, &interval_,
                      opt::Positive));
  PetscOptionsEnd();
  PetscCheck(boxes.size() % 6 == 0, comm, PETSC_ERR_USER_INPUT,
             "Option -dem_outlet_boxes has %zu numbers; it needs 6 per box (x0,y0,z0,x1,y1,z1).",
             boxes.size());
  for (std::size_t k = 0; k < boxes.size(); k += 6) {
    Box b{Vec3(boxes[k], boxes[k + 1], boxes[k + 2]), Vec3(boxes[k + 3], boxes[k + 4], boxes[k + 5])};
    PetscCheck(!b.empty(), comm, PETSC_ERR_USER_INPUT,
               "Outlet box %zu of -dem_outlet_boxes is empty: it needs x1 > x0, y1 > y0, z1 > z0.",
               k / 6 + 1);
    outlets_.push_back(b);
  }
  removed_count_.assign(sizes.size(), 0);
  interval_count_.assign(sizes.size(), 0);
  interval_mass_.assign(sizes.size(), 0.0);
  if (!outlets_.empty()) {
    csv_columns_ = {"t", "total_count", "total_kg_per_s"};
    for (std::size_t i = 0; i < sizes.size(); ++i) {
      csv_columns_.push_back("count_" + std::to_string(i));
      csv_columns_.push_back("kg_per_s_" + std::to_string(i));
    }
    csv_path_ = output_dir + "/transport.csv";
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

// Opened at the first row, so that a restarted run (restore) appends to the file of the run
// it continues instead of replacing it.
PetscErrorCode Removal::open_csv() {
  PetscFunctionBeginUser;
  if (!csv_open_ && !csv_path_.empty()) {
    PetscCall(csv_.open(comm_, csv_path_, csv_columns_, restored_));
    csv_open_ = true;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Removal::counters(std::vector<PetscReal> *c) const {
  const std::size_t n = removed_count_.size();
  std::vector<PetscReal> interval(2 * n);
  PetscFunctionBeginUser;
  for (std::size_t i = 0; i < n; ++i) interval[i] = interval_count_[i], interval[n + i] = interval_mass_[i];
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, interval.data(), (PetscMPIInt)(2 * n), MPIU_REAL, MPI_SUM, comm_));
  c->assign({(PetscReal)removed_total_, last_row_});
  for (PetscInt k : removed_count_) c->push_back((PetscReal)k);
  c->insert(c->end(), interval.begin(), interval.end());
  PetscFunctionReturn(PETSC_SUCCESS);
}

std::vector<PetscReal> Removal::rank_state() const {
  std::vector<PetscReal> r(interval_count_.begin(), interval_count_.end());
  r.insert(r.end(), interval_mass_.begin(), interval_mass_.end());
  return r;
}

PetscErrorCode Removal::restore(std::span<const PetscReal> c, std::span<const PetscReal> rank_state) {
  const std::size_t n = removed_count_.size();
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCheck(c.size() == counter_words(), comm_, PETSC_ERR_FILE_UNEXPECTED,
             "The checkpoint holds %zu removal counters but this run with %zu size classes needs "
             "%zu; restart with the options of the checkpointed run.",
             c.size(), n, counter_words());
  PetscCheck(rank_state.empty() || rank_state.size() == 2 * n, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED,
             "The checkpoint's per-rank removal state has %zu words, not %zu", rank_state.size(), 2 * n);
  PetscCallMPI(MPI_Comm_rank(comm_, &rank));
  removed_total_ = static_cast<PetscInt>(c[0]);
  last_row_ = c[1];
  for (std::size_t i = 0; i < n; ++i) removed_count_[i] = static_cast<PetscInt>(c[2 + i]);
  // This interval so far: each rank's own share (same rank count, bit for bit), or all of it
  // on rank 0 (another rank count: the sums of the rows are the same).
  const PetscReal *interval = rank_state.empty() ? c.data() + 2 + n : rank_state.data();
  const bool mine = !rank_state.empty() || rank == 0;
  for (std::size_t i = 0; i < n; ++i) {
    interval_count_[i] = mine ? static_cast<PetscInt>(interval[i]) : 0;
    interval_mass_[i] = mine ? interval[n + i] : 0.0;
  }
  restored_ = true;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Removal::step(ParticleStore *store, PetscReal t) {
  static PetscLogEvent event = -1;
  PetscFunctionBeginUser;
  if (event < 0) PetscCall(log::event("DEMRemove", &event));
  PetscCall(PetscLogEventBegin(event, 0, 0, 0, 0));
  const auto &b = store->bodies();
  doomed_.clear();
  // Without outlets the loop below only looks for a lost body: whether there is one follows
  // from the bounding box of the centres and the sum of their coordinates, which a non-finite
  // centre makes non-finite (min and max may skip a NaN; a sum of finite centres overflows only
  // far outside the domain, in any order). No test per body, and two centres at a time: the
  // column read as coordinates x y z x y z in three registers of two, whose lanes hold
  // (x, y), (z, x), (y, z). 7.5 instructions a body, the 19 of one Vec3 at a time before
  // (Removal::step 3.1 % of the instructions of a 1000-sphere pour; callgrind).
  bool all_inside = outlets_.empty();
  if (all_inside && store->owned_bodies() > 0) {
    using Two = Eigen::Array2d;
    const PetscReal *x = b.position.data()->data();
    const PetscInt n = 3 * store->owned_bodies(), pairs = n - n % 6;
    const Two big = Two::Constant(PETSC_MAX_REAL);
    Two lo0 = big, lo1 = big, lo2 = big, hi0 = -big, hi1 = -big, hi2 = -big;
    Two sum0 = Two::Zero(), sum1 = sum0, sum2 = sum0;
    for (PetscInt k = 0; k < pairs; k += 6) {
      const Two a = Eigen::Map<const Two>(x + k), c = Eigen::Map<const Two>(x + k + 2),
                e = Eigen::Map<const Two>(x + k + 4);
      // a.min(lo) rather than lo.min(a): SSE's operand order, no register copies.
      lo0 = a.min(lo0), lo1 = c.min(lo1), lo2 = e.min(lo2);
      hi0 = a.max(hi0), hi1 = c.max(hi1), hi2 = e.max(hi2);
      sum0 += a, sum1 += c, sum2 += e;
    }
    Vec3 low(std::min(lo0[0], lo1[1]), std::min(lo0[1], lo2[0]), std::min(lo1[0], lo2[1]));
    Vec3 high(std::max(hi0[0], hi1[1]), std::max(hi0[1], hi2[0]), std::max(hi1[0], hi2[1]));
    PetscReal sum = (sum0 + sum1 + sum2).sum();
    if (pairs < n) {  // an odd count: the last centre
      const Vec3 &last = b.position[store->owned_bodies() - 1];
      low = low.cwiseMin(last), high = high.cwiseMax(last), sum += last.sum();
    }
    all_inside = std::isfinite(sum) && domain_.contains(low) && domain_.contains(high);
  }
  for (PetscInt i = 0; !all_inside && i < store->owned_bodies(); ++i) {
    const Vec3 &x = b.position[i];
    bool out = false;
    for (const Box &o : outlets_) out = out || o.contains(x);
    if (out) {
      doomed_.push_back(i);
      ++interval_count_[b.size_class[i]];
      interval_mass_[b.size_class[i]] += b.mass[i];
      continue;
    }
    PetscCheck(domain_.contains(x), PETSC_COMM_SELF, PETSC_ERR_NOT_CONVERGED,
               "Body %lld (size class %d, d = %g m) left the domain [%g,%g]x[%g,%g]x[%g,%g] at "
               "t = %g s, at (%g, %g, %g) m with velocity (%g, %g, %g) m/s, without passing an "
               "outlet; a body went through a wall (time step too large for the contact, or an "
               "open side) or an outlet is missing (-dem_outlet_boxes).",
               (long long)b.id[i], (int)b.size_class[i], (double)b.diameter[i], domain_.lo.x(),
               domain_.hi.x(), domain_.lo.y(), domain_.hi.y(), domain_.lo.z(), domain_.hi.z(),
               (double)t, x.x(), x.y(), x.z(), b.velocity[i].x(), b.velocity[i].y(),
               b.velocity[i].z());
  }
  if (!doomed_.empty()) PetscCall(store->remove_bodies(doomed_));
  // Without outlets nothing is removed on any rank: no reduction (one fewer per step).
  if (!outlets_.empty()) {
    PetscInt local = static_cast<PetscInt>(doomed_.size()), global;
    PetscCallMPI(MPI_Allreduce(&local, &global, 1, MPIU_INT, MPI_SUM, comm_));
    removed_total_ += global;
  }
  if (!outlets_.empty() && t >= last_row_ + interval_ * (1.0 - 1e-9)) PetscCall(write_row(t));
  PetscCall(PetscLogEventEnd(event, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Removal::write_row(PetscReal t) {
  const std::size_t n = removed_count_.size();
  std::vector<PetscInt> count(n);
  std::vector<PetscReal> mass(n);
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Allreduce(interval_count_.data(), count.data(), (PetscMPIInt)n, MPIU_INT,
                             MPI_SUM, comm_));
  PetscCallMPI(MPI_Allreduce(interval_mass_.data(), mass.data(), (PetscMPIInt)n, MPIU_REAL,
                             MPI_SUM, comm_));
  PetscCall(open_csv());
  const PetscReal span = t - last_row_;
  std::vector<PetscReal> row = {t, 0.0, 0.0};
  for (std::size_t i = 0; i < n; ++i) {
    removed_count_[i] += count[i];
    row[1] += count[i];
    row[2] += span > 0 ? mass[i] / span : 0.0;
    row.push_back(static_cast<PetscReal>(count[i]));
    row.push_back(span > 0 ? mass[i] / span : 0.0);
  }
  PetscCall(csv_.row(row));
  std::fill(interval_count_.begin(), interval_count_.end(), 0);
  std::fill(interval_mass_.begin(), interval_mass_.end(), 0.0);
  last_row_ = t;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Removal::finish(PetscReal t) {
  PetscFunctionBeginUser;
  if (!outlets_.empty()) {
    if (t > last_row_) PetscCall(write_row(t));
    else PetscCall(open_csv());
    PetscCall(csv_.close());
    csv_open_ = false;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode check_body_count(MPI_Comm comm, const ParticleStore &store, PetscInt inserted,
                                PetscInt removed, PetscReal t) {
  PetscInt local = store.owned_bodies(), global;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Allreduce(&local, &global, 1, MPIU_INT, MPI_SUM, comm));
  PetscCheck(global == inserted - removed, comm, PETSC_ERR_PLIB,
             "At t = %g s there are %" PetscInt_FMT " bodies but %" PetscInt_FMT
             " were inserted and %" PetscInt_FMT " removed through outlets: %" PetscInt_FMT
             " bodies were lost or duplicated (a bug: please report it with the options file).",
             (double)t, global, inserted, removed, inserted - removed - global);
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace talus::dem
