// Multi-level linked cells (dense counting-sort grids) and the Verlet list (see include/talus/dem/neighbor_list.hpp).
#include "talus/dem/neighbor_list.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "talus/core/log.hpp"

namespace talus::dem {

namespace {

constexpr int kMaxLevels = 8;  // radius ratio up to 2^8 between the largest and smallest
// The half stencil of the linked cells: the 13 of the 26 neighbours that come after the cell in
// (z, y, x) order. In cell order those are, besides the cell's own spheres after the sphere,
// four ranges: the next cell along x, and the rows of three cells (dx = -1, 0, 1) at
// (dy, dz) = (1, 0), (-1, 1), (0, 1), (1, 1), each contiguous in the grid's cell order; listed
// here in that order (which fixes the candidate order, hence the order forces are summed in)
// by (dy, dz). Four ranges instead of 13 cells: fewer loops, each longer (callgrind, 1000-sphere
// pour: NeighborList::build 288.5 M -> 231.4 M instructions).
constexpr std::array<std::array<int, 2>, 4> kStencilRows = {{{1, 0}, {-1, 1}, {0, 1}, {1, 1}}};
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
    if (!has_history(pair_history.get(k))) continue;
    SphereKey a = reference_keys_[first[k]], b = reference_keys_[second[k]];
    const bool reversed = b < a;
    if (reversed) std::swap(a, b);
    saved_pairs_.add(a, b, oriented(pair_history.get(k), reversed));
  }
  for (std::size_t k = 0; k < wall_sphere.size(); ++k)
    if (has_history(wall_history.get(k)))
      saved_walls_.add(reference_keys_[wall_sphere[k]], static_cast<SphereKey>(wall_index[k]),
                       wall_history.get(k));
  for (const HistoryRecord &r : imported_) {
    if (r.b & kWallKey)
      saved_walls_.add(r.a, r.b & ~kWallKey, r.h);
    else
      saved_pairs_.add(r.a, r.b, r.h);
  }
  imported_.clear();
  saved_pairs_.index();
  saved_walls_.index();
}

void NeighborList::SavedHistory::index() {
  int bits = 1;  // at least two buckets (a shift by 64 would be undefined)
  while ((std::size_t(1) << bits) < records_.size() && bits < 31) ++bits;
  shift_ = 64 - bits;
  const std::size_t nbuckets = std::size_t(1) << bits;
  start_.assign(nbuckets + 1, 0);
  bucket_.resize(records_.size());
  for (std::size_t r = 0; r < records_.size(); ++r) {
    bucket_[r] = static_cast<std::uint32_t>(bucket_of(records_[r].a, records_[r].b));
    ++start_[bucket_[r] + 1];
  }
  for (std::size_t c = 0; c < nbuckets; ++c) start_[c + 1] += start_[c];
  sorted_.resize(records_.size());
  // Back to front from the bucket ends, as CellGrid::build: records keep their order in a bucket.
  for (std::size_t r = records_.size(); r-- > 0;) sorted_[--start_[bucket_[r] + 1]] = records_[r];
  for (std::size_t c = 0; c < nbuckets; ++c) start_[c] = start_[c + 1];
  start_[nbuckets] = static_cast<PetscInt>(records_.size());
}

namespace {
inline std::int64_t body_of(SphereKey k) { return static_cast<std::int64_t>(k >> kSphereKeyBits); }
}  // namespace

void NeighborList::pack_history(std::span<const std::int64_t> ids, std::vector<PetscInt> *counts,
                                std::vector<HistoryRecord> *out) const {
  // Most migrations send no body from most ranks (all of them on one rank): nothing to group.
  if (ids.empty()) {
    counts->clear();
    return;
  }
  // Group the touching contacts by owning body id once, then emit them in the order of `ids`.
  std::vector<std::pair<std::int64_t, HistoryRecord>> all;
  for (std::size_t k = 0; k < first.size(); ++k) {
    if (!has_history(pair_history.get(k))) continue;
    SphereKey a = reference_keys_[first[k]], b = reference_keys_[second[k]];
    const bool reversed = b < a;
    if (reversed) std::swap(a, b);
    all.push_back({body_of(a), {a, b, oriented(pair_history.get(k), reversed)}});
  }
  for (std::size_t k = 0; k < wall_sphere.size(); ++k)
    if (has_history(wall_history.get(k))) {
      const SphereKey a = reference_keys_[wall_sphere[k]];
      all.push_back({body_of(a), {a, kWallKey | SphereKey(wall_index[k]), wall_history.get(k)}});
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
  if (ids.empty()) return;
  std::vector<std::int64_t> gone(ids.begin(), ids.end());
  std::sort(gone.begin(), gone.end());
  auto leaving = [&](SphereKey a) { return std::binary_search(gone.begin(), gone.end(), body_of(a)); };
  for (std::size_t k = 0; k < first.size(); ++k) {
    const SphereKey a = std::min(reference_keys_[first[k]], reference_keys_[second[k]]);
    if (leaving(a)) pair_history.set(k, ContactHistory{});
  }
  for (std::size_t k = 0; k < wall_sphere.size(); ++k)
    if (leaving(reference_keys_[wall_sphere[k]])) wall_history.set(k, ContactHistory{});
  std::erase_if(imported_, [&](const HistoryRecord &r) { return leaving(r.a); });
}

void NeighborList::unpack_history(std::span<const HistoryRecord> records) {
  imported_.insert(imported_.end(), records.begin(), records.end());
}

void CellGrid::build(std::span<const Vec3> points, std::span<const PetscInt> members,
                     PetscReal min_cell) {
  const std::size_t m = members.size();
  Vec3 lo = Vec3::Constant(PETSC_MAX_REAL), hi = Vec3::Constant(-PETSC_MAX_REAL);
  for (PetscInt i : members) lo = lo.cwiseMin(points[i]), hi = hi.cwiseMax(points[i]);
  if (m == 0) lo = hi = Vec3::Zero();
  origin = lo;
  // No reach (no spheres, as on an empty rank): any cell will do, but it must be positive.
  cell = min_cell > 0 ? min_cell : 1.0;
  const double max_cells = 2.0 * static_cast<double>(m) + 64.0;
  for (;;) {
    double total = 1.0;
    for (int d = 0; d < 3; ++d) total *= std::floor((hi[d] - lo[d]) / cell) + 1.0;
    if (total <= max_cells) break;
    cell *= std::max(1.01, std::cbrt(total / max_cells));
  }
  for (int d = 0; d < 3; ++d) dims[d] = static_cast<std::int64_t>(std::floor((hi[d] - lo[d]) / cell)) + 1;
  const std::size_t ncells = static_cast<std::size_t>((dims[0] + 2) * (dims[1] + 2) * (dims[2] + 2));
  start.assign(ncells + 1, 0);
  cell_of_.resize(m);
  for (std::size_t k = 0; k < m; ++k) {
    const Vec3 &x = points[members[k]];
    cell_of_[k] = index(coordinate(x.x(), 0), coordinate(x.y(), 1), coordinate(x.z(), 2));
    ++start[cell_of_[k] + 1];
  }
  for (std::size_t c = 0; c < ncells; ++c) start[c + 1] += start[c];
  items.resize(m);
  // Fill back to front from the cell ends (start[c + 1] is the end of cell c), so the fill
  // needs no second array and members keep their relative order within a cell; start[c + 1]
  // then holds the beginning of cell c, shifted down to CSR form.
  for (std::size_t k = m; k-- > 0;) items[--start[cell_of_[k] + 1]] = members[k];
  for (std::size_t c = 0; c < ncells; ++c) start[c] = start[c + 1];
  start[ncells] = static_cast<PetscInt>(m);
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
  for (auto &level : levels_) {
    level.grid.build(s.position, level.spheres, 2.0 * level.max_radius + skin);
    level.placed.resize(level.grid.items.size());
    for (std::size_t a = 0; a < level.placed.size(); ++a)
      level.placed[a] = {s.position[level.grid.items[a]], s.radius[level.grid.items[a]]};
  }
}

[[gnu::always_inline]] inline void NeighborList::admit(const ParticleStore &store, PetscInt i, PetscInt j) {
  const Spheres &s = store.spheres();
  const Bodies &b = store.bodies();
  const PetscInt owned = store.owned_spheres();
  const PetscInt bi = s.body[i], bj = s.body[j];
  const std::int64_t id_i = b.id[bi], id_j = b.id[bj];
  if (id_j == id_i) return;  // same body (or its own periodic image)
  // Owned-ghost pairs belong to the rank owning the lower-id body, ghost-ghost to none (the
  // rule of include/talus/parallel/halo.hpp: computes_contact).
  if (i >= owned || j >= owned) {
    if (i >= owned && j >= owned) return;
    if ((i < owned) != (id_i < id_j)) return;
  }
  if ((b.flags[bi] & kFrozen) && (b.flags[bj] & kFrozen)) return;
  // Oriented by body id, not by memory or cell order: each contact is then evaluated with the
  // same operands whatever the rank count or the order of the store (rank-independent forces).
  first.push_back(id_i < id_j ? i : j);
  second.push_back(id_i < id_j ? j : i);
}

[[gnu::always_inline]] inline void NeighborList::scan(const ParticleStore &store, const Placed &pi, PetscInt i,
                               const Level &level, PetscInt e0, PetscInt e1) {
  if (hits_.size() < static_cast<std::size_t>(e1 - e0)) hits_.resize(e1 - e0);
  const Placed *placed = level.placed.data();
  PetscInt *hits = hits_.data();
  std::size_t n = 0;
  for (PetscInt e = e0; e < e1; ++e) {
    const PetscReal reach = pi.r + placed[e].r + skin_;
    hits[n] = e;
    n += (placed[e].x - pi.x).squaredNorm() < reach * reach;
  }
  for (std::size_t k = 0; k < n; ++k) admit(store, i, level.grid.items[hits[k]]);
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

  first.clear();
  second.clear();
  const int nlevels = static_cast<int>(levels_.size());
  for (int li = 0; li < nlevels; ++li) {
    const Level &level = levels_[li];
    const CellGrid &g = level.grid;
    std::array<std::int64_t, kStencilRows.size()> rows;  // first cell of each row, from the cell
    for (std::size_t k = 0; k < rows.size(); ++k) rows[k] = g.offset(-1, kStencilRows[k][0], kStencilRows[k][1]);
    // Same level, cell by cell, sphere by sphere: pairs within a cell once, and with the 13
    // cells after it (the half of the 26 neighbours with a positive offset in (z, y, x) order).
    for (std::int64_t iz = 0; iz < g.dims[2]; ++iz)
      for (std::int64_t iy = 0; iy < g.dims[1]; ++iy)
        for (std::int64_t ix = 0, c = g.index(0, iy, iz); ix < g.dims[0]; ++ix, ++c) {
          const PetscInt c0 = g.start[c], c1 = g.start[c + 1];
          if (c0 == c1) continue;
          PetscInt row[kStencilRows.size()][2];
          for (std::size_t k = 0; k < rows.size(); ++k) row[k][0] = g.start[c + rows[k]], row[k][1] = g.start[c + rows[k] + 3];
          const PetscInt next_end = g.start[c + 2];  // end of the next cell along x
          for (PetscInt a = c0; a < c1; ++a) {
            const Placed &pa = level.placed[a];
            const PetscInt i = g.items[a];
            scan(store, pa, i, level, a + 1, next_end);
            for (const auto &r : row) scan(store, pa, i, level, r[0], r[1]);
          }
        }
    // Smaller levels: each sphere of this level searches the box it can reach.
    for (int lj = li + 1; lj < nlevels; ++lj) {
      const Level &smaller = levels_[lj];
      if (smaller.spheres.empty()) continue;
      const CellGrid &h = smaller.grid;
      for (PetscInt i : level.spheres) {
        const Placed pi{s.position[i], s.radius[i]};
        const PetscReal reach = pi.r + smaller.max_radius + skin;
        std::int64_t lo[3], hi[3];
        for (int d = 0; d < 3; ++d) lo[d] = h.coordinate(pi.x[d] - reach, d), hi[d] = h.coordinate(pi.x[d] + reach, d);
        // A row of cells along x is one range of the cell order.
        for (std::int64_t iz = lo[2]; iz <= hi[2]; ++iz)
          for (std::int64_t iy = lo[1]; iy <= hi[1]; ++iy)
            scan(store, pi, i, smaller, h.start[h.index(lo[0], iy, iz)], h.start[h.index(hi[0], iy, iz) + 1]);
      }
    }
  }
  pair_constants.resize(first.size());
  pair_history.reset(first.size());
  for (std::size_t k = 0; k < first.size(); ++k) {
    const PetscInt i = first[k], j = second[k], bi = s.body[i], bj = s.body[j];
    const PetscReal ri = s.radius[i], rj = s.radius[j];
    PairConstants &c = pair_constants[k];
    c.effective_radius = ri * rj / (ri + rj);
    c.effective_mass = (b.flags[bi] & kFrozen)   ? b.mass[bj]
                       : (b.flags[bj] & kFrozen) ? b.mass[bi]
                                                 : b.mass[bi] * b.mass[bj] / (b.mass[bi] + b.mass[bj]);
    if (b.sphere_count[bi] == 1 && b.sphere_count[bj] == 1) pair_history.flags[k] = HistoryColumns::kSpheres;
  }
  reference_keys_.resize(n);
  for (PetscInt i = 0; i < n; ++i) reference_keys_[i] = sphere_key(b.id[s.body[i]], s.local[i]);
  // The contact pass right after the build (same positions) clears the history of every pair
  // that does not touch, so only touching candidates look theirs up (by the pass's own test).
  for (std::size_t k = 0; k < first.size() && !saved_pairs_.empty(); ++k) {
    const PetscInt i = first[k], j = second[k];
    const PetscReal touch = s.radius[i] + s.radius[j];
    if ((s.position[i] - s.position[j]).squaredNorm() >= touch * touch) continue;
    SphereKey lo = reference_keys_[i], hi = reference_keys_[j];
    const bool reversed = hi < lo;
    if (reversed) std::swap(lo, hi);
    if (const ContactHistory *h = saved_pairs_.find(lo, hi)) pair_history.set(k, oriented(*h, reversed));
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
  wall_history.reset(wall_sphere.size());
  for (std::size_t k = 0; k < wall_sphere.size() && !saved_walls_.empty(); ++k) {
    const ContactHistory *h =
        saved_walls_.find(reference_keys_[wall_sphere[k]], static_cast<SphereKey>(wall_index[k]));
    if (h) wall_history.set(k, *h);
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
  if (store.layout_version() != reference_layout_) return true;
  PetscReal moved2 = 0.0;
  const auto &x = store.spheres().position;
  for (std::size_t i = 0; i < x.size(); ++i)
    moved2 = std::max(moved2, (x[i] - reference_positions_[i]).squaredNorm());
  return stale_after(moved2, store, walls);
}

bool NeighborList::stale_after(PetscReal moved2, const ParticleStore &store,
                               const std::vector<std::unique_ptr<Wall>> &walls) const {
  if (store.layout_version() != reference_layout_ || wall_reference_.size() != walls.size())
    return true;
  // No spheres: no pair can form until a body arrives, which changes the layout. (Without
  // spheres the skin, a fraction of the smallest radius, is 0, and the test below would call
  // every list stale: a fluid-only coupled run then stopped on the parallel bound check.)
  if (store.spheres().position.empty()) return false;
  PetscReal wall_move = 0.0;
  for (std::size_t w = 0; w < walls.size(); ++w)
    wall_move = std::max(wall_move, (walls[w]->origin() - wall_reference_[w]).norm());
  const PetscReal allowed = 0.5 * skin_ - wall_move;
  return allowed <= 0 || moved2 > allowed * allowed;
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
