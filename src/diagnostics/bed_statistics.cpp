// Statistics of a sheared granular bed (see include/talus/diagnostics/bed_statistics.hpp).
#include "talus/diagnostics/bed_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace talus::diagnostics {

namespace {

constexpr PetscReal kNaN = std::numeric_limits<PetscReal>::quiet_NaN();

}  // namespace

GrainView owned_grains(const dem::ParticleStore &store) {
  const auto &b = store.bodies();
  const std::size_t n = static_cast<std::size_t>(store.owned_bodies());
  return GrainView{std::span(b.id).first(n), std::span(b.size_class).first(n),
                   std::span(b.diameter).first(n), std::span(b.position).first(n),
                   std::span(b.velocity).first(n)};
}

PetscReal sphere_slice_volume(PetscReal zc, PetscReal r, PetscReal z0, PetscReal z1) {
  const PetscReal a = std::max(z0 - zc, -r), b = std::min(z1 - zc, r);
  if (!(b > a)) return 0.0;
  const auto primitive = [r](PetscReal s) { return r * r * s - s * s * s / 3.0; };
  return PETSC_PI * (primitive(b) - primitive(a));
}

PetscErrorCode BedProfiles::setup(MPI_Comm comm, PetscReal z_lo, PetscReal z_hi, PetscInt bins,
                                  PetscReal area, PetscInt classes) {
  PetscFunctionBeginUser;
  PetscCheck(z_hi > z_lo && bins > 0 && area > 0 && classes > 0, comm, PETSC_ERR_ARG_OUTOFRANGE,
             "Bed profiles need z_hi > z_lo, bins > 0, area > 0 and classes > 0 (got %g, %g, "
             "%" PetscInt_FMT ", %g, %" PetscInt_FMT ")",
             (double)z_lo, (double)z_hi, bins, (double)area, classes);
  comm_ = comm;
  z_lo_ = z_lo;
  dz_ = (z_hi - z_lo) / bins;
  area_ = area;
  classes_ = classes;
  volume_.assign(bins, 0.0);
  class_volume_.assign(bins * classes, 0.0);
  momentum_.assign(bins, 0.0);
  samples_ = 0;
  PetscFunctionReturn(PETSC_SUCCESS);
}

void BedProfiles::reset() {
  std::fill(volume_.begin(), volume_.end(), 0.0);
  std::fill(class_volume_.begin(), class_volume_.end(), 0.0);
  std::fill(momentum_.begin(), momentum_.end(), 0.0);
  samples_ = 0;
}

void BedProfiles::add_sample(const GrainView &grains) {
  const PetscInt n = bins();
  for (std::size_t p = 0; p < grains.size(); ++p) {
    const PetscReal r = 0.5 * grains.diameter[p], zc = grains.position[p].z();
    const PetscReal ux = grains.velocity[p].x();
    const PetscInt cls = std::clamp<PetscInt>(grains.size_class[p], 0, classes_ - 1);
    // Bins the sphere overlaps; the end bins take the parts beyond the range.
    const PetscInt first = std::clamp<PetscInt>(
        static_cast<PetscInt>(std::floor((zc - r - z_lo_) / dz_)), 0, n - 1);
    const PetscInt last = std::clamp<PetscInt>(
        static_cast<PetscInt>(std::floor((zc + r - z_lo_) / dz_)), 0, n - 1);
    for (PetscInt b = first; b <= last; ++b) {
      const PetscReal z0 = b == 0 ? -PETSC_MAX_REAL : z_lo_ + b * dz_;
      const PetscReal z1 = b == n - 1 ? PETSC_MAX_REAL : z_lo_ + (b + 1) * dz_;
      const PetscReal v = sphere_slice_volume(zc, r, z0, z1);
      volume_[b] += v;
      class_volume_[b * classes_ + cls] += v;
      momentum_[b] += v * ux;
    }
  }
  ++samples_;
}

std::vector<PetscReal> BedProfiles::rank_sums() const {
  std::vector<PetscReal> sums;
  sums.reserve(sum_words());
  sums.insert(sums.end(), volume_.begin(), volume_.end());
  sums.insert(sums.end(), momentum_.begin(), momentum_.end());
  sums.insert(sums.end(), class_volume_.begin(), class_volume_.end());
  return sums;
}

PetscErrorCode BedProfiles::global_sums(std::vector<PetscReal> *sums) const {
  PetscFunctionBeginUser;
  *sums = rank_sums();
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, sums->data(), (PetscMPIInt)sums->size(), MPIU_REAL,
                             MPI_SUM, comm_));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode BedProfiles::restore_sums(std::span<const PetscReal> sums, PetscInt samples) {
  const std::size_t n = volume_.size();
  PetscFunctionBeginUser;
  PetscCheck(sums.size() == sum_words(), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED,
             "The checkpoint's bed profiles hold %zu sums, this run's %zu (other "
             "-segregation_profile_bins?)",
             sums.size(), sum_words());
  std::copy(sums.begin(), sums.begin() + n, volume_.begin());
  std::copy(sums.begin() + n, sums.begin() + 2 * n, momentum_.begin());
  std::copy(sums.begin() + 2 * n, sums.end(), class_volume_.begin());
  samples_ = samples;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode BedProfiles::result(Result *r) const {
  const PetscInt n = bins();
  std::vector<PetscReal> sums;
  PetscFunctionBeginUser;
  PetscCall(global_sums(&sums));
  r->samples = samples_;
  r->z.resize(n);
  r->phi.assign(n, kNaN);
  r->velocity.assign(n, kNaN);
  r->phi_class.assign(classes_, std::vector<PetscReal>(n, kNaN));
  const PetscReal bin_volume = samples_ * area_ * dz_;
  for (PetscInt b = 0; b < n; ++b) {
    r->z[b] = z_lo_ + (b + 0.5) * dz_;
    if (samples_ == 0) continue;
    const PetscReal v = sums[b];
    r->phi[b] = v / bin_volume;
    for (PetscInt c = 0; c < classes_; ++c) r->phi_class[c][b] = sums[2 * n + b * classes_ + c] / bin_volume;
    if (v > 0) r->velocity[b] = sums[n + b] / v;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode bed_surface_height(std::span<const PetscReal> z, std::span<const PetscReal> phi,
                                  PetscReal dz, PetscReal *surface, PetscReal *bulk_phi) {
  PetscFunctionBeginUser;
  PetscInt top = -1;
  for (std::size_t b = 0; b < phi.size(); ++b)
    if (phi[b] > 0) top = static_cast<PetscInt>(b);
  PetscCheck(top >= 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG,
             "The packing-fraction profile is empty: no grains to find a bed surface in");
  const PetscReal z_bottom = z[0] - 0.5 * dz, z_top = z[top] + 0.5 * dz;
  const PetscReal filled = z_top - z_bottom;
  PetscReal sum = 0.0;
  PetscInt count = 0;
  for (PetscInt b = 0; b <= top; ++b) {
    if (z[b] < z_bottom + 0.25 * filled || z[b] > z_bottom + 0.75 * filled) continue;
    sum += phi[b];
    ++count;
  }
  PetscCheck(count > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG,
             "The packing-fraction profile has too few bins (%" PetscInt_FMT
             " filled) to find a bed surface; use more bins",
             top + 1);
  *bulk_phi = sum / count;
  const PetscReal half = 0.5 * *bulk_phi;
  *surface = z_top;
  for (PetscInt b = top; b >= 0; --b) {
    if (phi[b] < half) continue;
    if (b == top) {
      *surface = z[b];
    } else {  // between centre b (>= half) and b + 1 (< half)
      const PetscReal w = (phi[b] - half) / (phi[b] - phi[b + 1]);
      *surface = z[b] + w * (z[b + 1] - z[b]);
    }
    break;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

CouetteNumbers couette_numbers(PetscReal lid_speed, PetscReal liquid_height, PetscReal nu,
                               PetscReal rho_f, PetscReal rho_p, PetscReal g, PetscReal d) {
  CouetteNumbers c;
  c.shear_stress = rho_f * nu * lid_speed / liquid_height;
  c.reynolds = lid_speed * liquid_height / nu;
  c.shields = c.shear_stress / ((rho_p - rho_f) * g * d);
  return c;
}

PetscErrorCode mean_heights(MPI_Comm comm, const GrainView &grains, PetscInt classes,
                            std::vector<PetscReal> *height, std::vector<PetscInt> *count) {
  PetscFunctionBeginUser;
  std::vector<PetscReal> sums(2 * classes, 0.0);  // sum of z, count
  for (std::size_t p = 0; p < grains.size(); ++p) {
    const PetscInt c = grains.size_class[p];
    PetscCheck(c >= 0 && c < classes, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
               "Grain %" PetscInt64_FMT " has size class %" PetscInt_FMT
               " outside the %" PetscInt_FMT " classes of the run",
               (PetscInt64)grains.id[p], c, classes);
    sums[c] += grains.position[p].z();
    sums[classes + c] += 1.0;
  }
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, sums.data(), (PetscMPIInt)sums.size(), MPIU_REAL,
                             MPI_SUM, comm));
  height->resize(classes);
  count->resize(classes);
  for (PetscInt c = 0; c < classes; ++c) {
    (*count)[c] = static_cast<PetscInt>(sums[classes + c]);
    (*height)[c] = (*count)[c] > 0 ? sums[c] / sums[classes + c] : kNaN;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode TrackedGrains::select(MPI_Comm comm, dem::ParticleStore *store,
                                     std::int32_t size_class, PetscInt count, PetscReal x_c,
                                     PetscReal y_c, PetscReal z_surface, PetscReal z_half,
                                     PetscReal period_x) {
  PetscFunctionBeginUser;
  comm_ = comm;
  period_x_ = period_x;
  ids_.clear();
  std::vector<PetscReal> heights;
  auto &b = store->bodies();
  const PetscInt owned = store->owned_bodies();
  for (PetscInt k = 1; k <= count; ++k) {
    const Vec3 target(x_c, y_c, z_surface - (k - 0.5) * (z_surface - z_half) / count);
    // (distance, id) of this rank's nearest candidate, then the global minimum of both in turn.
    PetscReal best[2] = {PETSC_MAX_REAL, PETSC_MAX_REAL};
    for (PetscInt p = 0; p < owned; ++p) {
      if (b.size_class[p] != size_class) continue;
      if (std::find(ids_.begin(), ids_.end(), b.id[p]) != ids_.end()) continue;
      const PetscReal dist = (b.position[p] - target).norm();
      const PetscReal id = static_cast<PetscReal>(b.id[p]);
      if (dist < best[0] || (dist == best[0] && id < best[1])) best[0] = dist, best[1] = id;
    }
    PetscReal nearest = best[0];
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &nearest, 1, MPIU_REAL, MPI_MIN, comm));
    PetscCheck(nearest < PETSC_MAX_REAL, comm, PETSC_ERR_USER_INPUT,
               "Only %zu grains of size class %d to track, but %" PetscInt_FMT
               " were asked for; lower the number of tracked grains",
               ids_.size(), (int)size_class, count);
    PetscReal id = best[0] == nearest ? best[1] : PETSC_MAX_REAL;
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &id, 1, MPIU_REAL, MPI_MIN, comm));
    ids_.push_back(static_cast<std::int64_t>(id));
    PetscReal z = PETSC_MIN_REAL;  // the chosen grain's height, from its owner
    for (PetscInt p = 0; p < owned; ++p)
      if (b.id[p] == ids_.back()) z = b.position[p].z();
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &z, 1, MPIU_REAL, MPI_MAX, comm));
    heights.push_back(z);
  }
  // Numbered from the highest down: the nearest grains to the targets need not be in order.
  std::vector<std::size_t> order(ids_.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t c) { return heights[a] > heights[c]; });
  std::vector<std::int64_t> sorted;
  for (std::size_t k : order) sorted.push_back(ids_[k]);
  ids_ = std::move(sorted);
  for (PetscInt p = 0; p < owned; ++p)
    if (std::find(ids_.begin(), ids_.end(), b.id[p]) != ids_.end()) b.flags[p] |= dem::kTracked;
  slots_.assign(ids_.size() * 6, 0.0);
  last_x_.assign(ids_.size(), 0.0);
  offset_x_.assign(ids_.size(), 0.0);
  recorded_ = false;
  PetscFunctionReturn(PETSC_SUCCESS);
}

std::vector<PetscReal> TrackedGrains::checkpoint_words(PetscInt count) const {
  std::vector<PetscReal> words(1 + 3 * count, 0.0);
  words[0] = recorded_ ? 1.0 : 0.0;
  for (std::size_t k = 0; k < ids_.size() && k < static_cast<std::size_t>(count); ++k) {
    words[1 + k] = static_cast<PetscReal>(ids_[k]);  // ids below 2^53: exact
    words[1 + count + k] = last_x_[k];
    words[1 + 2 * count + k] = offset_x_[k];
  }
  return words;
}

PetscErrorCode TrackedGrains::restore(MPI_Comm comm, std::span<const PetscReal> words, PetscReal period_x) {
  PetscFunctionBeginUser;
  PetscCheck(words.size() % 3 == 1, comm, PETSC_ERR_FILE_UNEXPECTED,
             "The checkpoint's tracked grains are truncated (%zu words)", words.size());
  const std::size_t count = words.size() / 3;
  comm_ = comm;
  period_x_ = period_x;
  recorded_ = words[0] != 0;
  ids_.resize(count);
  last_x_.resize(count);
  offset_x_.resize(count);
  for (std::size_t k = 0; k < count; ++k) {
    ids_[k] = static_cast<std::int64_t>(words[1 + k]);
    last_x_[k] = words[1 + count + k];
    offset_x_[k] = words[1 + 2 * count + k];
  }
  slots_.assign(count * 6, 0.0);
  PetscFunctionReturn(PETSC_SUCCESS);
}

const std::vector<std::string> &TrackedGrains::columns() {
  static const std::vector<std::string> names{"t", "grain", "id", "x", "y", "z", "u_x", "u_z"};
  return names;
}

PetscErrorCode TrackedGrains::record(PetscReal t, const dem::ParticleStore &store,
                                     std::vector<std::vector<PetscReal>> *rows) {
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  std::fill(slots_.begin(), slots_.end(), 0.0);
  const auto &b = store.bodies();
  // Slot layout per grain: found (1 on its owner), x, y, z, u_x, u_z.
  for (PetscInt p = 0; p < store.owned_bodies(); ++p) {
    if (!(b.flags[p] & dem::kTracked)) continue;
    const auto it = std::find(ids_.begin(), ids_.end(), b.id[p]);
    if (it == ids_.end()) continue;
    PetscReal *s = &slots_[6 * (it - ids_.begin())];
    s[0] = 1.0, s[1] = b.position[p].x(), s[2] = b.position[p].y(), s[3] = b.position[p].z();
    s[4] = b.velocity[p].x(), s[5] = b.velocity[p].z();
  }
  PetscCallMPI(MPI_Comm_rank(comm_, &rank));
  PetscCallMPI(MPI_Reduce(rank == 0 ? MPI_IN_PLACE : slots_.data(), slots_.data(),
                          (PetscMPIInt)slots_.size(), MPIU_REAL, MPI_SUM, 0, comm_));
  if (rank == 0) {
    for (std::size_t k = 0; k < ids_.size(); ++k) {
      const PetscReal *s = &slots_[6 * k];
      PetscCheck(s[0] == 1.0, PETSC_COMM_SELF, PETSC_ERR_PLIB,
                 "Tracked grain %zu (id %" PetscInt64_FMT ") was found on %g ranks, not one",
                 k + 1, (PetscInt64)ids_[k], (double)s[0]);
      if (recorded_ && period_x_ > 0) {
        const PetscReal jump = s[1] - last_x_[k];
        if (jump > 0.5 * period_x_) offset_x_[k] -= period_x_;
        if (jump < -0.5 * period_x_) offset_x_[k] += period_x_;
      }
      last_x_[k] = s[1];
      rows->push_back({t, (PetscReal)(k + 1), (PetscReal)ids_[k], s[1] + offset_x_[k], s[2],
                       s[3], s[4], s[5]});
    }
  }
  recorded_ = true;
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace talus::diagnostics
