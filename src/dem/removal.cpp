// Outlets, transport rate per size class, and the checks that no body is lost (see
// include/talus/dem/removal.hpp). Tests: tests/unit/removal_test.cpp.
#include "talus/dem/removal.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "talus/core/log.hpp"
#include "talus/core/options.hpp"
#include "talus/dem/lanes.hpp"

// The lost-body test runs on packets (lanes.hpp), always inlined; GCC reports their ABI at the
// end of the file, past any pop.
#pragma GCC diagnostic ignored "-Wpsabi"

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

namespace {

// Whether the `count` centres at x are all inside `domain` and finite: from the bounding box of
// the centres and the sum of their coordinates, which a non-finite centre makes non-finite (min
// and max may skip a NaN; a sum of finite centres overflows only far outside the domain, in any
// order). No test per body, and four centres at a time: the column read as coordinates
// x y z x y z ... in three packets of four, whose lanes hold (x, y, z, x), (y, z, x, y),
// (z, x, y, z). 7.5 instructions a body in pairs of SSE2 registers, the 19 of one Vec3 at a
// time before that (Removal::step 3.1 % of the instructions of a 1000-sphere pour; callgrind).
[[gnu::always_inline]] inline bool centres_inside_in_packets(const Box &domain, const Vec3 *x, PetscInt count) {
  using P = lanes::Packet4;
  if (count == 0) return true;
  const PetscReal *c = x->data();
  const PetscInt whole = count - count % 4;
  const P big = lanes::broadcast<P>(PETSC_MAX_REAL);
  P lo0 = big, lo1 = big, lo2 = big, hi0 = -big, hi1 = -big, hi2 = -big, sum = lanes::broadcast<P>(0.0);
  for (PetscInt k = 0; k < 3 * whole; k += 12) {
    const P a = lanes::load<P>(c + k), d = lanes::load<P>(c + k + 4), e = lanes::load<P>(c + k + 8);
    lo0 = a < lo0 ? a : lo0, lo1 = d < lo1 ? d : lo1, lo2 = e < lo2 ? e : lo2;
    hi0 = a > hi0 ? a : hi0, hi1 = d > hi1 ? d : hi1, hi2 = e > hi2 ? e : hi2;
    sum += a + d + e;
  }
  const auto min4 = [](PetscReal p, PetscReal q, PetscReal r, PetscReal s) { return std::min({p, q, r, s}); };
  const auto max4 = [](PetscReal p, PetscReal q, PetscReal r, PetscReal s) { return std::max({p, q, r, s}); };
  Vec3 low(min4(lo0[0], lo0[3], lo1[2], lo2[1]), min4(lo0[1], lo1[0], lo1[3], lo2[2]),
           min4(lo0[2], lo1[1], lo2[0], lo2[3]));
  Vec3 high(max4(hi0[0], hi0[3], hi1[2], hi2[1]), max4(hi0[1], hi1[0], hi1[3], hi2[2]),
            max4(hi0[2], hi1[1], hi2[0], hi2[3]));
  PetscReal total = (sum[0] + sum[1]) + (sum[2] + sum[3]);
  for (PetscInt i = whole; i < count; ++i) low = low.cwiseMin(x[i]), high = high.cwiseMax(x[i]), total += x[i].sum();
  return std::isfinite(total) && domain.contains(low) && domain.contains(high);
}
[[gnu::target("avx2")]] bool centres_inside_avx2(const Box &domain, const Vec3 *x, PetscInt count) {
  return centres_inside_in_packets(domain, x, count);
}
bool centres_inside(const Box &domain, const Vec3 *x, PetscInt count) {
  if (lanes::packets() == lanes::Packets::kAvx2) return centres_inside_avx2(domain, x, count);
  return centres_inside_in_packets(domain, x, count);
}

}  // namespace

PetscErrorCode Removal::step(ParticleStore *store, PetscReal t) {
  static PetscLogEvent event = -1;
  PetscFunctionBeginUser;
  if (event < 0) PetscCall(log::event("DEMRemove", &event));
  PetscCall(PetscLogEventBegin(event, 0, 0, 0, 0));
  const auto &b = store->bodies();
  doomed_.clear();
  // Without outlets the loop below only looks for a lost body (centres_inside).
  const bool all_inside = outlets_.empty() && centres_inside(domain_, b.position.data(), store->owned_bodies());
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
