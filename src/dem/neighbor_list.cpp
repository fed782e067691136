// Multi-level hashed linked cells and the Verlet list (see include/talus/dem/neighbor_list.hpp).
#include "talus/dem/neighbor_list.hpp"

#include <algorithm>
#include <cmath>

#include "talus/core/log.hpp"

namespace talus::dem {

namespace {

constexpr int kMaxLevels = 8;          // radius ratio up to 2^8 between the largest and smallest
constexpr std::int64_t kCellBias = 1 << 20;  // cell coordinates in (-2^20, 2^20) per direction

inline std::int64_t pack_cell(std::int64_t ix, std::int64_t iy, std::int64_t iz) {
  return ((ix + kCellBias) << 42) | ((iy + kCellBias) << 21) | (iz + kCellBias);
}
inline std::size_t bucket_of(std::int64_t key, std::size_t mask) {
  return static_cast<std::size_t>((static_cast<std::uint64_t>(key) * 0x9E3779B97F4A7C15ull) >> 20) &
         mask;
}
inline bool has_history(const ContactHistory &h) {
  return h.tangential.squaredNorm() > 0 || h.rolling.squaredNorm() > 0;
}
// Saved and travelling pair history is oriented from the lower sphere key to the higher one;
// the list orients a pair (first, second) by sphere index, which migration can reverse. The
// springs are antisymmetric in the pair (relative displacement and rotation of i w.r.t. j), so
// a reversed pair carries the negated history.
inline ContactHistory oriented(const ContactHistory &h, bool reversed) {
  return reversed ? ContactHistory{-h.tangential, -h.rolling} : h;
}

}  // namespace

void NeighborList::save_history(const ParticleStore &store) {
  saved_pairs_.clear();
  saved_walls_.clear();
  for (std::size_t k = 0; k < first.size(); ++k) {
    if (!has_history(pair_history[k])) continue;
    SphereKey a = reference_keys_[first[k]], b = reference_keys_[second[k]];
    const bool reversed = b < a;
    if (reversed) std::swap(a, b);
    saved_pairs_.push_back({a, b, oriented(pair_history[k], reversed)});
  }
  for (std::size_t k = 0; k < wall_sphere.size(); ++k)
    if (has_history(wall_history[k]))
      saved_walls_.push_back({reference_keys_[wall_sphere[k]],
                              static_cast<SphereKey>(wall_index[k]), wall_history[k]});
  for (const HistoryRecord &r : imported_) {
    if (r.b & kWallKey)
      saved_walls_.push_back({r.a, r.b & ~kWallKey, r.h});
    else
      saved_pairs_.push_back({r.a, r.b, r.h});
  }
  imported_.clear();
  std::sort(saved_pairs_.begin(), saved_pairs_.end());
  std::sort(saved_walls_.begin(), saved_walls_.end());
}

namespace {
inline std::int64_t body_of(SphereKey k) { return static_cast<std::int64_t>(k >> kSphereKeyBits); }
}  // namespace

void NeighborList::pack_history(std::span<const std::int64_t> ids, std::vector<PetscInt> *counts,
                                std::vector<HistoryRecord> *out) const {
  // Group the touching contacts by owning body id once, then emit them in the order of `ids`.
  std::vector<std::pair<std::int64_t, HistoryRecord>> all;
  for (std::size_t k = 0; k < first.size(); ++k) {
    if (!has_history(pair_history[k])) continue;
    SphereKey a = reference_keys_[first[k]], b = reference_keys_[second[k]];
    const bool reversed = b < a;
    if (reversed) std::swap(a, b);
    all.push_back({body_of(a), {a, b, oriented(pair_history[k], reversed)}});
  }
  for (std::size_t k = 0; k < wall_sphere.size(); ++k)
    if (has_history(wall_history[k])) {
      const SphereKey a = reference_keys_[wall_sphere[k]];
      all.push_back({body_of(a), {a, kWallKey | SphereKey(wall_index[k]), wall_history[k]}});
    }
  for (const HistoryRecord &r : imported_) all.push_back({body_of(r.a), r});
  std::stable_sort(all.begin(), all.end(),
                   [](const auto &x, const auto &y) { return x.first < y.first; });
  counts->assign(ids.size(), 0);
  for (std::size_t i = 0; i < ids.size(); ++i) {
    auto it = std::lower_bound(all.begin(), all.end(), ids[i],
                               [](const auto &x, std::int64_t id) { return x.first < id; });
    for (; it != all.end() && it->first == ids[i]; ++it) {
      out->push_back(it->second);
      ++(*counts)[i];
    }
  }
}

void NeighborList::erase_history(std::span<const std::int64_t> ids) {
  std::vector<std::int64_t> gone(ids.begin(), ids.end());
  std::sort(gone.begin(), gone.end());
  auto leaving = [&](SphereKey a) { return std::binary_search(gone.begin(), gone.end(), body_of(a)); };
  for (std::size_t k = 0; k < first.size(); ++k) {
    const SphereKey a = std::min(reference_keys_[first[k]], reference_keys_[second[k]]);
    if (leaving(a)) pair_history[k] = ContactHistory{};
  }
  for (std::size_t k = 0; k < wall_sphere.size(); ++k)
    if (leaving(reference_keys_[wall_sphere[k]])) wall_history[k] = ContactHistory{};
  std::erase_if(imported_, [&](const HistoryRecord &r) { return leaving(r.a); });
}

void NeighborList::unpack_history(std::span<const HistoryRecord> records) {
  imported_.insert(imported_.end(), records.begin(), records.end());
}

void NeighborList::bin_levels(const ParticleStore &store, PetscReal skin) {
  const Spheres &s = store.spheres();
  const PetscInt n = store.total_spheres();
  PetscReal rmax = 0.0;
  for (PetscInt i = 0; i < n; ++i) rmax = std::max(rmax, s.radius[i]);
  level_of_.resize(n);
  int nlevels = 1;
  for (PetscInt i = 0; i < n; ++i) {
    const int l = std::min(kMaxLevels - 1, static_cast<int>(std::floor(std::log2(rmax / s.radius[i]))));
    level_of_[i] = l;
    nlevels = std::max(nlevels, l + 1);
  }
  levels_.resize(nlevels);
  for (auto &level : levels_) {
    level.max_radius = 0.0;
    level.spheres.clear();
  }
  for (PetscInt i = 0; i < n; ++i) {
    Level &level = levels_[level_of_[i]];
    level.max_radius = std::max(level.max_radius, s.radius[i]);
    level.spheres.push_back(i);
  }
  std::vector<PetscInt> sorted;
  for (auto &level : levels_) {
    const std::size_t m = level.spheres.size();
    level.cell = 2.0 * level.max_radius + skin;
    std::size_t buckets = 16;
    while (buckets < 2 * m) buckets *= 2;
    level.bucket_start.assign(buckets + 1, 0);
    level.cell_keys.resize(m);
    if (m == 0) continue;
    std::vector<std::int64_t> keys(m);
    for (std::size_t k = 0; k < m; ++k) {
      const Vec3 &x = s.position[level.spheres[k]];
      keys[k] = pack_cell(static_cast<std::int64_t>(std::floor(x.x() / level.cell)),
                          static_cast<std::int64_t>(std::floor(x.y() / level.cell)),
                          static_cast<std::int64_t>(std::floor(x.z() / level.cell)));
      ++level.bucket_start[bucket_of(keys[k], buckets - 1) + 1];
    }
    for (std::size_t b = 0; b < buckets; ++b) level.bucket_start[b + 1] += level.bucket_start[b];
    sorted.assign(m, 0);
    std::vector<PetscInt> fill(level.bucket_start.begin(), level.bucket_start.end() - 1);
    for (std::size_t k = 0; k < m; ++k) {
      const PetscInt slot = fill[bucket_of(keys[k], buckets - 1)]++;
      sorted[slot] = level.spheres[k];
      level.cell_keys[slot] = keys[k];
    }
    level.spheres.swap(sorted);
  }
}

PetscErrorCode NeighborList::build(const ParticleStore &store,
                                   const std::vector<std::unique_ptr<Wall>> &walls, PetscReal skin) {
  static PetscLogEvent event = -1;
  PetscFunctionBeginUser;
  if (event < 0) PetscCall(log::event("DEMNeighbor", &event));
  PetscCall(PetscLogEventBegin(event, 0, 0, 0, 0));
  save_history(store);
  skin_ = skin;
  const Spheres &s = store.spheres();
  const Bodies &b = store.bodies();
  const PetscInt n = store.total_spheres(), owned = store.owned_spheres();
  for (PetscInt i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d)
      PetscCheck(std::isfinite(s.position[i][d]), PETSC_COMM_SELF, PETSC_ERR_FP,
                 "Sphere %" PetscInt_FMT " of body %lld has a non-finite position: the DEM "
                 "step is unstable (check the time step against the contact time)",
                 i, (long long)b.id[s.body[i]]);
  bin_levels(store, skin);
  for (const auto &level : levels_)
    for (PetscInt i : level.spheres)
      PetscCheck(std::abs(s.position[i].maxCoeff()) / level.cell < kCellBias - 2 &&
                     std::abs(s.position[i].minCoeff()) / level.cell < kCellBias - 2,
                 PETSC_COMM_SELF, PETSC_ERR_SUP,
                 "Sphere %" PetscInt_FMT " at (%g, %g, %g) is more than 10^6 cells from the "
                 "origin; the neighbour grid cannot address it",
                 i, (double)s.position[i].x(), (double)s.position[i].y(), (double)s.position[i].z());

  first.clear();
  second.clear();
  for (PetscInt i = 0; i < n; ++i) {
    const int li = level_of_[i];
    const Vec3 &xi = s.position[i];
    const PetscReal ri = s.radius[i];
    const std::int64_t id_i = b.id[s.body[i]];
    const bool frozen_i = b.flags[s.body[i]] & kFrozen;
    for (int lj = li; lj < static_cast<int>(levels_.size()); ++lj) {
      const Level &level = levels_[lj];
      if (level.spheres.empty()) continue;
      const std::size_t mask = level.bucket_start.size() - 2;
      const PetscReal reach = ri + level.max_radius + skin;
      std::int64_t lo[3], hi[3];
      for (int d = 0; d < 3; ++d) {
        lo[d] = static_cast<std::int64_t>(std::floor((xi[d] - reach) / level.cell));
        hi[d] = static_cast<std::int64_t>(std::floor((xi[d] + reach) / level.cell));
      }
      for (std::int64_t ix = lo[0]; ix <= hi[0]; ++ix)
        for (std::int64_t iy = lo[1]; iy <= hi[1]; ++iy)
          for (std::int64_t iz = lo[2]; iz <= hi[2]; ++iz) {
            const std::int64_t key = pack_cell(ix, iy, iz);
            const std::size_t bucket = bucket_of(key, mask);
            for (PetscInt k = level.bucket_start[bucket]; k < level.bucket_start[bucket + 1]; ++k) {
              if (level.cell_keys[k] != key) continue;  // another cell in the same bucket
              const PetscInt j = level.spheres[k];
              if (lj == li && j <= i) continue;  // each same-level pair once
              const std::int64_t id_j = b.id[s.body[j]];
              if (id_j == id_i) continue;  // same body (or its own periodic image)
              // Owned-ghost pairs belong to the rank owning the lower-id body, ghost-ghost to
              // none (the rule of include/talus/parallel/halo.hpp: computes_contact).
              if (i >= owned || j >= owned) {
                if (i >= owned && j >= owned) continue;
                if ((i < owned) != (id_i < id_j)) continue;
              }
              if (frozen_i && (b.flags[s.body[j]] & kFrozen)) continue;
              const PetscReal reach_ij = ri + s.radius[j] + skin;
              if ((s.position[j] - xi).squaredNorm() >= reach_ij * reach_ij) continue;
              first.push_back(i);
              second.push_back(j);
            }
          }
    }
  }
  pair_history.assign(first.size(), ContactHistory{});
  reference_keys_.resize(n);
  for (PetscInt i = 0; i < n; ++i) reference_keys_[i] = sphere_key(b.id[s.body[i]], s.local[i]);
  for (std::size_t k = 0; k < first.size() && !saved_pairs_.empty(); ++k) {
    SavedHistory probe{reference_keys_[first[k]], reference_keys_[second[k]], {}};
    const bool reversed = probe.b < probe.a;
    if (reversed) std::swap(probe.a, probe.b);
    auto it = std::lower_bound(saved_pairs_.begin(), saved_pairs_.end(), probe);
    if (it != saved_pairs_.end() && it->a == probe.a && it->b == probe.b)
      pair_history[k] = oriented(it->h, reversed);
  }

  wall_sphere.clear();
  wall_index.clear();
  WallContact c;
  for (PetscInt i = 0; i < owned; ++i) {
    if (b.flags[s.body[i]] & kFrozen) continue;
    for (std::size_t w = 0; w < walls.size(); ++w)
      if (walls[w]->touch(s.position[i], s.radius[i], skin, &c)) {
        wall_sphere.push_back(i);
        wall_index.push_back(static_cast<std::int32_t>(w));
      }
  }
  wall_history.assign(wall_sphere.size(), ContactHistory{});
  for (std::size_t k = 0; k < wall_sphere.size() && !saved_walls_.empty(); ++k) {
    const SavedHistory probe{reference_keys_[wall_sphere[k]], static_cast<SphereKey>(wall_index[k]), {}};
    auto it = std::lower_bound(saved_walls_.begin(), saved_walls_.end(), probe);
    if (it != saved_walls_.end() && it->a == probe.a && it->b == probe.b) wall_history[k] = it->h;
  }

  reference_positions_.assign(s.position.begin(), s.position.end());
  wall_reference_.resize(walls.size());
  for (std::size_t w = 0; w < walls.size(); ++w) wall_reference_[w] = walls[w]->origin();
  reference_layout_ = store.layout_version();
  ++builds_;
  PetscCall(PetscLogEventEnd(event, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

bool NeighborList::stale(const ParticleStore &store,
                         const std::vector<std::unique_ptr<Wall>> &walls) const {
  if (store.layout_version() != reference_layout_ || wall_reference_.size() != walls.size())
    return true;
  PetscReal wall_move = 0.0;
  for (std::size_t w = 0; w < walls.size(); ++w)
    wall_move = std::max(wall_move, (walls[w]->origin() - wall_reference_[w]).norm());
  const PetscReal allowed = 0.5 * skin_ - wall_move;
  if (allowed <= 0) return true;
  const PetscReal allowed2 = allowed * allowed;
  const auto &x = store.spheres().position;
  for (std::size_t i = 0; i < x.size(); ++i)
    if ((x[i] - reference_positions_[i]).squaredNorm() > allowed2) return true;
  return false;
}

PetscReal NeighborList::margin(const ParticleStore &store,
                               const std::vector<std::unique_ptr<Wall>> &walls) const {
  if (store.layout_version() != reference_layout_ || wall_reference_.size() != walls.size())
    return -PETSC_MAX_REAL;
  PetscReal wall_move = 0.0, move2 = 0.0;
  for (std::size_t w = 0; w < walls.size(); ++w)
    wall_move = std::max(wall_move, (walls[w]->origin() - wall_reference_[w]).norm());
  const auto &x = store.spheres().position;
  for (PetscInt i = 0; i < store.owned_spheres(); ++i)
    move2 = std::max(move2, (x[i] - reference_positions_[i]).squaredNorm());
  return 0.5 * skin_ - wall_move - std::sqrt(move2);
}

}  // namespace talus::dem
