// Verlet neighbour list of the DEM: candidate sphere pairs and sphere-wall pairs closer than
// the skin, found with linked cells, kept until some sphere (or wall) has moved more than half
// the skin since the build. Each candidate carries its contact history, which survives
// rebuilds (matched by SphereKey, so it is also valid after migration).
//
// Size ratios (10:1 in the debris valley): spheres are binned into levels by radius (a level
// spans a factor 2), each level has its own cell grid of cell size 2 r_max(level) + skin, and
// a sphere searches its own level (the half stencil: its own cell and the 13 cells after it,
// so each pair is met once) and every level of smaller spheres over the box it can reach.
// Cost stays ~ N (no large cells full of small spheres, no quadratic blow-up).
// Each grid is a dense array over the bounding box of its spheres, filled by a counting sort
// (CSR cell starts, no hashing); a grid that would have more than ~2 cells per sphere (a few
// spheres spread over a large domain) gets larger cells instead, which only adds candidates
// to the distance test, so no dense array ever outgrows the particle count.
//
// Pairs: both spheres of different bodies (ids differ), not both frozen; owned-owned pairs, and
// owned-ghost pairs only when the owned body has the lower id, so each contact is computed on
// exactly one rank (the rule of include/talus/parallel/halo.hpp, computes_contact; the ghost's
// share goes home by the halo's reverse sum). Contact history therefore lives with the
// lower-id body and moves with it (pack_history / unpack_history).
// Option: -dem_skin_fraction (read by the DEM system).
// Tests: tests/unit/dem_neighbor_test.cpp (against all pairs by brute force at 10:1).
#pragma once
#include <petscsys.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "talus/core/petsc_compat.hpp"
#include "talus/dem/contact_model.hpp"
#include "talus/dem/particles.hpp"
#include "talus/dem/walls.hpp"

namespace talus::dem {

// Spheres (or bodies) sorted by the cells of a dense grid over their bounding box: a counting
// sort into CSR cell starts. Used for each level of the neighbour list and for the spatial
// ordering of the particle store (DemSystem).
// The grid is padded with a layer of empty cells on every side, so a cell's 26 neighbours
// are at fixed index offsets and the neighbour list's stencil needs no bounds tests.
struct CellGrid {
  Vec3 origin = Vec3::Zero();
  PetscReal cell = 0.0;
  std::int64_t dims[3] = {1, 1, 1};  // cells holding the bounding box (padding excluded)
  std::vector<PetscInt> start;  // CSR: the items of cell c are items[start[c], start[c+1])
  std::vector<PetscInt> items;  // member indices, sorted by cell
  // Bins `members` (indices into `points`) with cells of at least `min_cell`, enlarged so
  // that the grid has at most 2 * members + 64 cells (padding excluded).
  void build(std::span<const Vec3> points, std::span<const PetscInt> members, PetscReal min_cell);
  // Cell coordinate along d of a point, clamped to the grid.
  std::int64_t coordinate(PetscReal x, int d) const {
    const auto c = static_cast<std::int64_t>(std::floor((x - origin[d]) / cell));
    return c < 0 ? 0 : (c >= dims[d] ? dims[d] - 1 : c);
  }
  // Index of cell (ix, iy, iz), each coordinate in [-1, dims] (-1 and dims: the padding).
  std::int64_t index(std::int64_t ix, std::int64_t iy, std::int64_t iz) const {
    return ((iz + 1) * (dims[1] + 2) + iy + 1) * (dims[0] + 2) + ix + 1;
  }
  // Index offset of the neighbour (dx, dy, dz) of any cell.
  std::int64_t offset(int dx, int dy, int dz) const { return (dz * (dims[1] + 2) + dy) * (dims[0] + 2) + dx; }

 private:
  std::vector<std::int64_t> cell_of_;  // scratch, parallel to members
};

class NeighborList {
 public:
  // Rebuilds the candidates, carrying over the history of pairs that were touching.
  PetscErrorCode build(const ParticleStore &store, const std::vector<std::unique_ptr<Wall>> &walls,
                       PetscReal skin);
  // True when the list must be rebuilt before the next force evaluation: a sphere moved more
  // than skin/2 (walls' translation included), or spheres were added, removed or exchanged.
  bool stale(const ParticleStore &store, const std::vector<std::unique_ptr<Wall>> &walls) const;
  // The same test given the largest squared displacement `moved2` of the spheres from
  // reference_positions() (found by a pass that moves them anyway: kick_drift_place).
  bool stale_after(PetscReal moved2, const ParticleStore &store,
                   const std::vector<std::unique_ptr<Wall>> &walls) const;
  // Sphere positions at the build, indexed like the store's spheres; null when the layout
  // changed since (the list is stale whatever the positions).
  const Vec3 *reference_positions(const ParticleStore &store) const {
    return store.layout_version() == reference_layout_ ? reference_positions_.data() : nullptr;
  }
  // How much farther every owned sphere may still move before the list is stale: skin/2 minus
  // the largest wall translation and the largest owned-sphere displacement since the build;
  // -PETSC_MAX_REAL when spheres were added, removed or exchanged. Parallel runs reduce it
  // over ranks to decide the rebuild globally (DemSystem::step); ghosts are left out (their
  // owners account for them).
  PetscReal margin(const ParticleStore &store, const std::vector<std::unique_ptr<Wall>> &walls) const;
  PetscInt builds() const { return builds_; }

  // Contact history travelling with bodies (migration, checkpoints): fixed-size records that
  // carry their own keys. A sphere-sphere record belongs to the body of its lower-id sphere, a
  // sphere-wall record to the sphere's body. Records of bodies not (or no longer) here are
  // kept until the next build matches them.
  struct HistoryRecord {
    SphereKey a, b;  // sphere keys, a < b, history oriented from a to b; for a wall: a = sphere,
                     // b = kWallKey | wall index
    ContactHistory h;
  };
  static constexpr SphereKey kWallKey = SphereKey(1) << 63;
  // Appends the touching contacts of bodies `ids` to `out`, (*counts)[k] per ids[k].
  void pack_history(std::span<const std::int64_t> ids, std::vector<PetscInt> *counts,
                    std::vector<HistoryRecord> *out) const;
  // Forgets the contacts of bodies `ids` (they left this rank).
  void erase_history(std::span<const std::int64_t> ids);
  // Adds records (from pack_history on any rank); the next build attaches them.
  void unpack_history(std::span<const HistoryRecord> records);

  // What the contact of a sphere-sphere candidate needs that stays fixed while the list holds
  // it (radii, masses, frozen flags and bodies change only with the layout, which rebuilds the
  // list), found once per build instead of once per touching pair and step: two divisions and
  // the frozen and clump tests (callgrind, 1000-sphere pour: 1.4 % fewer instructions).
  //   effective_radius R* = r_i r_j / (r_i + r_j)
  //   effective_mass   m* = m_i m_j / (m_i + m_j), or the other body's mass if one is frozen
  //                    (a fixed obstacle; the list holds no pair of two frozen bodies)
  // and, in the history's flags, whether both bodies are single spheres (kSpheres, see
  // ContactGeometry): 16 bytes, not 24 with a bool.
  struct PairConstants {
    PetscReal effective_radius, effective_mass;
  };
  // Contact history of the candidates as columns: a law without rolling resistance then reads
  // and writes 24 bytes per touching candidate instead of 48, and a candidate that stays apart
  // costs a byte read (its flags) instead of rewriting its zero history every step (the pair
  // list and its history miss L2 at 10,000 spheres).
  struct HistoryColumns {
    static constexpr std::uint8_t kLive = 1;     // the history may be non-zero: clear() writes it
    static constexpr std::uint8_t kSpheres = 2;  // (sphere pairs) both bodies are single spheres
    std::vector<Vec3> tangential, rolling;
    std::vector<std::uint8_t> flags;
    std::size_t size() const { return flags.size(); }
    ContactHistory get(std::size_t k) const { return {tangential[k], rolling[k]}; }
    void set(std::size_t k, const ContactHistory &h) {
      tangential[k] = h.tangential;
      rolling[k] = h.rolling;
      flags[k] |= kLive;
    }
    // Zeroes the history of candidate k (its spheres are apart), writing only if it is live.
    void clear(std::size_t k) {
      if (!(flags[k] & kLive)) return;
      tangential[k].setZero();
      rolling[k].setZero();
      flags[k] &= ~kLive;
    }
    // n candidates with zero history and no flags.
    void reset(std::size_t n) {
      tangential.assign(n, Vec3::Zero());
      rolling.assign(n, Vec3::Zero());
      flags.assign(n, 0);
    }
  };
  // Sphere-sphere candidates (sphere indices), their constants and their history.
  std::vector<PetscInt> first, second;
  std::vector<PairConstants> pair_constants;
  HistoryColumns pair_history;
  // Sphere-wall candidates and their history.
  std::vector<PetscInt> wall_sphere;
  std::vector<std::int32_t> wall_index;
  HistoryColumns wall_history;

 private:
  void bin_levels(const ParticleStore &store, PetscReal skin);
  void save_history(const ParticleStore &store);

  PetscReal skin_ = 0.0;
  PetscInt builds_ = 0;
  std::vector<Vec3> reference_positions_;  // sphere positions at the build
  std::vector<SphereKey> reference_keys_;  // sphere keys at the build (for history transfer)
  std::vector<Vec3> wall_reference_;       // wall origins at the build
  std::uint64_t reference_layout_ = ~std::uint64_t(0);
  // Level grids (reused between builds: no allocation once sizes settle).
  // A sphere's position and radius, copied in the order of its level's cells, so the distance
  // test, which rejects most of the pairs the stencil meets, reads contiguous memory.
  struct Placed {
    Vec3 x;
    PetscReal r;
  };
  struct Level {
    PetscReal max_radius = 0.0;
    std::vector<PetscInt> spheres;  // members of this level
    CellGrid grid;
    std::vector<Placed> placed;  // parallel to grid.items
  };
  // Appends the candidates among the spheres [e0, e1) of `level` (in its cell order) for
  // sphere i, placed at pi: closer than r_i + r_j + skin, then different bodies, the ownership
  // rule, not both frozen. The distance test rejects most of the pairs the stencil meets, in
  // no predictable pattern, so it gathers the spheres within reach without a branch (in hits_)
  // and the other tests (admit) run on those only.
  void scan(const ParticleStore &store, const Placed &pi, PetscInt i, const Level &level,
            PetscInt e0, PetscInt e1);
  void admit(const ParticleStore &store, PetscInt i, PetscInt j);
  std::vector<PetscInt> hits_;
  std::vector<Level> levels_;
  std::vector<std::int32_t> level_of_;
  // History carried over a rebuild, found by its pair of keys: the records grouped by a hash
  // of the keys into about one bucket per record with a counting sort (CSR starts), so a
  // lookup compares about one record, and no comparison sort is needed. It replaced a sorted
  // array and binary search: their branches were 11 % of all mispredictions of the pour.
  class SavedHistory {
   public:
    void clear() { records_.clear(); }
    void add(SphereKey a, SphereKey b, const ContactHistory &h) { records_.push_back({a, b, h}); }
    bool empty() const { return records_.empty(); }
    // Groups the added records into buckets (after the last add, before find).
    void index();
    // The history of pair (a, b), or null. A key pair added twice finds its first record.
    const ContactHistory *find(SphereKey a, SphereKey b) const {
      const std::size_t bucket = bucket_of(a, b);
      for (PetscInt r = start_[bucket]; r < start_[bucket + 1]; ++r)
        if (sorted_[r].a == a && sorted_[r].b == b) return &sorted_[r].h;
      return nullptr;
    }

   private:
    struct Record {
      SphereKey a, b;
      ContactHistory h;
    };
    std::size_t bucket_of(SphereKey a, SphereKey b) const {  // the high bits of a multiplicative hash
      return static_cast<std::size_t>(((a * 0x9E3779B97F4A7C15ull) ^ (b * 0xC2B2AE3D27D4EB4Full)) >> shift_);
    }
    std::vector<Record> records_, sorted_;
    std::vector<PetscInt> start_ = {0, 0, 0};  // two empty buckets before the first index()
    std::vector<std::uint32_t> bucket_;  // scratch: the bucket of each record
    int shift_ = 63;                     // 64 - log2(bucket count)
  };
  SavedHistory saved_pairs_, saved_walls_;
  std::vector<HistoryRecord> imported_;  // unpacked, waiting for the next build
};

}  // namespace talus::dem
