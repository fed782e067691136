// The per-contact pieces of the DEM contact pass (DemSystem::compute_forces) and the fused pass.
//
// A contact pass finds the touching candidates of the neighbour list, evaluates the contact law
// and adds forces and torques to the bodies. With rolling resistance or cohesion it goes through
// the batch (ContactBatch: gather a chunk, run the three model families on it, apply), because
// those models are separate batched stages. Without them (rolling none, cohesion none: the pour
// benchmark and most scenes) the law is the only stage, and the fused pass does all three in one
// loop over the candidates, keeping each contact in registers instead of writing some twenty
// columns of the batch and reading them back (callgrind, small pour: 22 % fewer instructions
// in the contact pass). The fused pass evaluates the law of sphere pairs in SIMD packets
// (ContactLanes: the law's square roots and divisions cost per packet about what one costs per
// contact; 10k pour 13 % less CPU time). Both passes use the same inline pieces below
// (geometry, law, application) in the same candidate order, and the packets the operations of
// the doubles, so their forces are bit-identical; tests/unit/dem_system_test.cpp checks it
// (FusedContactPassMatchesBatch).
//
// Contact laws provide the per-contact evaluation once, on number type T (a double, or a
// packet of contacts in SIMD lanes: lanes.hpp), as
//   template <class T> struct Pair;                     // constants of a material pair, with
//                                                       // fields(): std::tie of its T members
//   Pair<PetscReal> prepare(const PairProperties &p) const;
//   template <class T> ContactOutput<T> evaluate(const Pair<T> &, const ContactInput<T> &,
//                                                lanes::Vector3<T> *tangential, PetscReal dt) const;
// and derive from ContactLaw<Law>, which makes both the batched compute() (T = double) and
// fused_pass() (sphere pairs in packets, walls with T = double).
#pragma once
#include <petscsys.h>

#include <algorithm>
#include <array>
#include <memory>
#include <tuple>
#include <utility>
#include <vector>

#include "talus/dem/contact_model.hpp"
#include "talus/dem/lanes.hpp"
#include "talus/dem/neighbor_list.hpp"
#include "talus/dem/particles.hpp"
#include "talus/dem/walls.hpp"

namespace talus::dem {

TALUS_LANES_BEGIN  // packets in ContactLanes and the laws

// What the last force evaluation found.
struct ContactStats {
  PetscInt sphere_contacts = 0, wall_contacts = 0;
  PetscReal max_overlap = 0.0, max_normal_force = 0.0;
};

// One touching contact, by the sign conventions of contact_model.hpp, with the lever arms
// (contact point minus each body's centre) and the two bodies (body_j = -1 for a wall). For a
// pair of single-sphere bodies (`spheres`) the lever arms are along the normal, -arm_i n and
// arm_j n (arm: sphere centre to contact point), and lever_i, lever_j are not set.
struct ContactGeometry {
  Vec3 normal, velocity, lever_i, lever_j;
  PetscReal overlap, effective_radius, effective_mass, arm_i, arm_j;
  PetscInt body_i, body_j;
  bool spheres;
};

// Raw columns of the particle store for the contact loops: Eigen's SSE stores may alias
// anything, so through the vectors every store would reload every column's data pointer.
struct ContactColumns {
  ContactColumns(ParticleStore &store, const NeighborList &neighbors)
      : pair_constants(neighbors.pair_constants.data()), pair_flags(neighbors.pair_history.flags.data()),
        sphere_position(store.spheres().position.data()), radius(store.spheres().radius.data()),
        body_of(store.spheres().body.data()), material(store.spheres().material.data()),
        body_position(store.bodies().position.data()), velocity(store.bodies().velocity.data()),
        angular_velocity(store.bodies().angular_velocity.data()), mass(store.bodies().mass.data()),
        force(store.bodies().force.data()), torque(store.bodies().torque.data()) {}

  // Geometry of candidate pair k, spheres (i, j); false when the spheres do not touch.
  [[gnu::always_inline]] bool pair(std::size_t k, PetscInt i, PetscInt j, ContactGeometry *c) const {
    Vec3 d;
    PetscReal dist2;
    if (!touching(i, j, &d, &dist2)) return false;
    pair_geometry(k, i, j, d, dist2, c);
    return true;
  }
  // Whether spheres i and j overlap, with their offset d = x_i - x_j and |d|^2.
  [[gnu::always_inline]] bool touching(PetscInt i, PetscInt j, Vec3 *d, PetscReal *dist2) const {
    *d = sphere_position[i] - sphere_position[j];
    const PetscReal reach = radius[i] + radius[j];
    *dist2 = d->squaredNorm();
    return !(*dist2 >= reach * reach);
  }
  // The geometry of touching pair k from touching()'s d and dist2.
  [[gnu::always_inline]] void pair_geometry(std::size_t k, PetscInt i, PetscInt j, const Vec3 &d,
                                            PetscReal dist2, ContactGeometry *c) const {
    const PetscReal ri = radius[i], rj = radius[j], reach = ri + rj;
    // Divisions are slow: the normal takes one (not three); R* and m* come with the list.
    const PetscReal dist = std::sqrt(dist2), gap = reach - dist;
    const PetscInt bi = body_of[i], bj = body_of[j];
    const Vec3 nk = d * (1.0 / dist);
    const PetscReal arm_i = ri - 0.5 * gap;
    const NeighborList::PairConstants &constants = pair_constants[k];
    c->normal = nk;
    c->overlap = gap;
    // ghost bodies have sphere_count 0 (the general case)
    c->spheres = pair_flags[k] & NeighborList::HistoryColumns::kSpheres;
    if (c->spheres) {
      // Each sphere's centre is its body's centre of mass: with lever arms -arm_i n and
      // arm_j n the velocity of the contact point takes one cross product instead of two
      // (and apply() both torques one instead of two); the same up to rounding.
      c->arm_i = arm_i;
      c->arm_j = rj - 0.5 * gap;
      c->velocity = velocity[bi] - velocity[bj] -
                    (arm_i * angular_velocity[bi] + c->arm_j * angular_velocity[bj]).cross(nk);
    } else {
      const Vec3 point = sphere_position[i] - arm_i * nk;
      c->lever_i = point - body_position[bi];
      c->lever_j = point - body_position[bj];
      c->velocity = velocity[bi] + angular_velocity[bi].cross(c->lever_i) - velocity[bj] -
                    angular_velocity[bj].cross(c->lever_j);
    }
    c->effective_radius = constants.effective_radius;
    c->effective_mass = constants.effective_mass;
    c->body_i = bi;
    c->body_j = bj;
  }

  // Geometry of sphere i against wall w; false when they do not touch.
  [[gnu::always_inline]] bool wall(const Wall &w, PetscInt i, ContactGeometry *c) const {
    WallContact wc;
    if (!w.touch(sphere_position[i], radius[i], 0.0, &wc) || wc.overlap <= 0) return false;
    const PetscInt bi = body_of[i];
    c->lever_i = wc.point - body_position[bi];
    c->normal = wc.normal;
    c->overlap = wc.overlap;
    c->velocity = velocity[bi] + angular_velocity[bi].cross(c->lever_i) - w.velocity_at(wc.point);
    c->effective_radius = radius[i];
    c->effective_mass = mass[bi];
    c->body_i = bi;
    c->body_j = -1;
    c->spheres = false;
    return true;
  }

  // Adds force f on body i (and -f on body j) at the contact point, plus the extra torques of
  // a rolling model (null: none), and the contact to the statistics.
  [[gnu::always_inline]] void apply(const ContactGeometry &c, const Vec3 &f, PetscReal normal_force,
                                    const Vec3 *torque_i, const Vec3 *torque_j,
                                    ContactStats *stats) const {
    stats->max_overlap = std::max(stats->max_overlap, c.overlap);
    stats->max_normal_force = std::max(stats->max_normal_force, normal_force);
    force[c.body_i] += f;
    if (c.spheres) {  // lever_i x f = -arm_i (n x f), lever_j x (-f) = -arm_j (n x f)
      const Vec3 nf = c.normal.cross(f);
      torque[c.body_i] += torque_i ? Vec3(-c.arm_i * nf + *torque_i) : Vec3(-c.arm_i * nf);
      force[c.body_j] -= f;
      torque[c.body_j] += torque_j ? Vec3(-c.arm_j * nf + *torque_j) : Vec3(-c.arm_j * nf);
      return;
    }
    torque[c.body_i] += torque_i ? Vec3(c.lever_i.cross(f) + *torque_i) : c.lever_i.cross(f);
    if (c.body_j < 0) return;
    force[c.body_j] -= f;
    torque[c.body_j] += torque_j ? Vec3(c.lever_j.cross(-f) + *torque_j) : c.lever_j.cross(-f);
  }

  const NeighborList::PairConstants *pair_constants;
  const std::uint8_t *pair_flags;
  const Vec3 *sphere_position;
  const PetscReal *radius;
  const PetscInt *body_of;
  const std::int32_t *material;
  const Vec3 *body_position, *velocity, *angular_velocity;
  const PetscReal *mass;
  Vec3 *force, *torque;
};

// f(a_i, b_i) for the members of two std::tie tuples of the same length (Pair::fields()).
template <class F, class... A, class... B>
[[gnu::always_inline]] inline void zip_fields(std::tuple<A &...> a, std::tuple<B &...> b, F f) {
  static_assert(sizeof...(A) == sizeof...(B));
  [&]<std::size_t... I>(std::index_sequence<I...>) __attribute__((always_inline)) {
    (f(std::get<I>(a), std::get<I>(b)), ...);
  }(std::index_sequence_for<A...>{});
}

// The law of one contact in doubles, with the store's Eigen vectors: the batch and the walls.
template <class Law>
[[gnu::always_inline]] inline ContactOutput<PetscReal> evaluate_contact(
    const Law &law, const typename Law::template Pair<PetscReal> &constants, const Vec3 &normal,
    PetscReal overlap, const Vec3 &velocity, PetscReal effective_radius, PetscReal effective_mass,
    Vec3 *tangential, PetscReal dt) {
  lanes::Vector3<PetscReal> xi = law_vector(*tangential);
  const ContactOutput<PetscReal> out = law.evaluate(
      constants,
      ContactInput<PetscReal>{law_vector(normal), overlap, law_vector(velocity), effective_radius,
                              effective_mass},
      &xi, dt);
  *tangential = eigen_vector(xi);
  return out;
}

// Touching sphere pairs of the fused pass as columns (structure of arrays), one contact per
// lane, for the law's packets: the inputs of ContactInput, the tangential history (in and
// out), the pair's constants and the outputs. 64 lanes: with the sweep's Touching and the
// ContactGeometry of each lane the pass stays within a 32 KB L1 cache.
template <class Law>
struct ContactLanes {
  static constexpr std::size_t kSize = 64;
  using Column = std::array<PetscReal, kSize>;
  alignas(32) Column normal[3], velocity[3], tangential[3], force[3];
  alignas(32) Column overlap, effective_radius, effective_mass, normal_force;
  alignas(32) typename Law::template Pair<Column> constants;
  // With one material every contact has the same constants: the packets broadcast these and
  // `constants` stays unfilled (10k pour: no material-pair lookup and five stores less per
  // contact).
  bool shared = false;
  typename Law::template Pair<PetscReal> shared_constants{};

  [[gnu::always_inline]] void set(std::size_t l, const ContactGeometry &c, const Vec3 &xi) {
    for (int a = 0; a < 3; ++a)
      normal[a][l] = c.normal[a], velocity[a][l] = c.velocity[a], tangential[a][l] = xi[a];
    overlap[l] = c.overlap;
    effective_radius[l] = c.effective_radius;
    effective_mass[l] = c.effective_mass;
  }
  [[gnu::always_inline]] void set_constants(std::size_t l,
                                            typename Law::template Pair<PetscReal> &pair) {
    zip_fields(constants.fields(), pair.fields(), [l](Column &to, PetscReal from) { to[l] = from; });
  }
  static Vec3 vector(const Column (&c)[3], std::size_t l) { return {c[0][l], c[1][l], c[2][l]}; }

  // The law on lanes [0, n): in packets of 4 with AVX2, else of 2 (SSE2, baseline x86-64).
  // Lanes past n up to the packet's end copy lane n - 1, so they compute nothing undefined.
  void evaluate(const Law &law, std::size_t n, PetscReal dt) {
    for (std::size_t l = n; l % 4 != 0; ++l) {
      for (Column *c : {&normal[0], &normal[1], &normal[2], &velocity[0], &velocity[1],
                        &velocity[2], &tangential[0], &tangential[1], &tangential[2], &overlap,
                        &effective_radius, &effective_mass})
        (*c)[l] = (*c)[n - 1];
      if (!shared)
        zip_fields(constants.fields(), constants.fields(),
                   [l, n](Column &to, const Column &from) { to[l] = from[n - 1]; });
    }
#if defined(__x86_64__)
    if (lanes::packets() == lanes::Packets::kAvx2) return evaluate_avx2(law, n, dt);
#endif
    evaluate_packets<lanes::Packet2>(law, n, dt);
  }

 private:
  // No FMA with target("avx2") (GCC keeps it a separate feature): a * b + c rounds twice, as
  // in the scalar code, and the packets' results stay bit for bit the doubles'.
#if defined(__x86_64__)
  [[gnu::target("avx2")]] void evaluate_avx2(const Law &law, std::size_t n, PetscReal dt) {
    evaluate_packets<lanes::Packet4>(law, n, dt);
  }
#endif
  template <class P>
  [[gnu::always_inline]] void evaluate_packets(const Law &law, std::size_t n, PetscReal dt) {
    using lanes::load, lanes::store;
    typename Law::template Pair<P> broadcast;
    zip_fields(broadcast.fields(), shared_constants.fields(),
               [](P &to, PetscReal from) __attribute__((always_inline)) {
                 to = lanes::broadcast<P>(from);
               });
    for (std::size_t l = 0; l < n; l += lanes::kWidth<P>) {
      auto vector = [l](const Column(&c)[3]) __attribute__((always_inline)) {
        return lanes::Vector3<P>{load<P>(&c[0][l]), load<P>(&c[1][l]), load<P>(&c[2][l])};
      };
      typename Law::template Pair<P> pair = broadcast;
      if (!shared)
        zip_fields(pair.fields(), constants.fields(),
                   [l](P &to, const Column &from) __attribute__((always_inline)) {
                     to = load<P>(&from[l]);
                   });
      lanes::Vector3<P> xi = vector(tangential);
      const ContactOutput<P> out = law.evaluate(
          pair,
          ContactInput<P>{vector(normal), load<P>(&overlap[l]), vector(velocity),
                          load<P>(&effective_radius[l]), load<P>(&effective_mass[l])},
          &xi, dt);
      store(out.force.x, &force[0][l]), store(out.force.y, &force[1][l]);
      store(out.force.z, &force[2][l]);
      store(xi.x, &tangential[0][l]), store(xi.y, &tangential[1][l]), store(xi.z, &tangential[2][l]);
      store(out.normal_force, &normal_force[l]);
    }
  }
};

// Everything the fused pass reads and writes: the store's columns, the candidates with their
// history, the walls, the material pairs and the statistics.
struct ContactPass {
  static constexpr std::size_t kFusedChunk = 256;  // candidates per sweep (10 KB of Touching)
  ContactColumns columns;
  NeighborList &neighbors;
  const std::vector<std::unique_ptr<Wall>> &walls;
  const MaterialTable &materials;
  ContactStats &stats;

  // The fused loop of law `law`: sphere pairs, then walls, in candidate order (as the batch).
  template <class Law>
  void run(const Law &law, PetscReal dt) {
    const PairProperties *last = nullptr;
    typename Law::template Pair<PetscReal> constants{};
    // The law's constants are recomputed only when the material pair changes.
    auto pair_constants = [&](const PairProperties &p) __attribute__((always_inline)) -> auto & {
      if (&p != last) constants = law.prepare(p), last = &p;
      return constants;
    };
    const PetscInt *first = neighbors.first.data(), *second = neighbors.second.data();
    // Only the tangential history: the fused pass runs without rolling resistance.
    NeighborList::HistoryColumns &pairs = neighbors.pair_history, &wall_pairs = neighbors.wall_history;
    Vec3 *pair_tangential = pairs.tangential.data(), *wall_tangential = wall_pairs.tangential.data();
    std::uint8_t *pair_flags = pairs.flags.data(), *wall_flags = wall_pairs.flags.data();
    const std::size_t npairs = neighbors.first.size();
    // In chunks: a sweep finds the touching candidates without a branch on touching, which
    // about half of the candidates are, unpredictably (10k pour: 2.4 of 4.35 per sphere); the
    // contacts found then go through the law in SIMD lanes (ContactLanes) and their forces are
    // applied in candidate order, as the batch does, so the sums are the same.
    struct Touching {
      Vec3 d;
      PetscReal dist2;
      std::size_t k;
    };
    Touching touching[kFusedChunk];
    using Lanes = ContactLanes<Law>;
    ContactGeometry geometry[Lanes::kSize];
    Lanes lanes;
    lanes.shared = materials.size() == 1;
    if (lanes.shared) lanes.shared_constants = law.prepare(materials.pair(0, 0));
    for (std::size_t k0 = 0; k0 < npairs; k0 += kFusedChunk) {
      const std::size_t k1 = std::min(npairs, k0 + kFusedChunk);
      std::size_t n = 0;
      for (std::size_t k = k0; k < k1; ++k) {
        Touching &t = touching[n];
        const bool touch = columns.touching(first[k], second[k], &t.d, &t.dist2);
        t.k = k;
        n += touch;
        // Rare and so predictable: a contact that has just opened. `&` of the bool and the flag
        // bit (kLive is bit 0), not `&&`: a branch on `touch` alone would be mispredicted about
        // every other candidate. Not `(... & kLive) != 0` either: with it, GCC 12's code ran the
        // 10,000-sphere pour 7 % slower (CPU 13.8 against 12.9 s, A/B). So -Wparentheses,
        // which asks for one of those, is off for this line.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wparentheses"
        if (!touch & (pair_flags[k] & NeighborList::HistoryColumns::kLive)) pairs.clear(k);
#pragma GCC diagnostic pop
      }
      for (std::size_t m0 = 0; m0 < n; m0 += Lanes::kSize) {
        const std::size_t m1 = std::min(n, m0 + Lanes::kSize);
        for (std::size_t m = m0; m < m1; ++m) {
          const std::size_t k = touching[m].k;
          const PetscInt i = first[k], j = second[k];
          columns.pair_geometry(k, i, j, touching[m].d, touching[m].dist2, &geometry[m - m0]);
          lanes.set(m - m0, geometry[m - m0], pair_tangential[k]);
          if (!lanes.shared)
            lanes.set_constants(
                m - m0, pair_constants(materials.pair(columns.material[i], columns.material[j])));
        }
        lanes.evaluate(law, m1 - m0, dt);
        for (std::size_t m = m0; m < m1; ++m) {
          const std::size_t l = m - m0, k = touching[m].k;
          columns.apply(geometry[l], Lanes::vector(lanes.force, l), lanes.normal_force[l], nullptr,
                        nullptr, &stats);
          pair_tangential[k] = Lanes::vector(lanes.tangential, l);
          pair_flags[k] |= NeighborList::HistoryColumns::kLive;
        }
      }
      stats.sphere_contacts += static_cast<PetscInt>(n);
    }
    ContactGeometry c;
    for (std::size_t k = 0; k < neighbors.wall_sphere.size(); ++k) {
      const PetscInt i = neighbors.wall_sphere[k];
      const Wall &w = *walls[neighbors.wall_index[k]];
      if (!columns.wall(w, i, &c)) {
        wall_pairs.clear(k);
        continue;
      }
      const ContactOutput<PetscReal> out =
          evaluate_contact(law, pair_constants(materials.pair(columns.material[i], w.material())),
                           c.normal, c.overlap, c.velocity, c.effective_radius, c.effective_mass,
                           &wall_tangential[k], dt);
      columns.apply(c, eigen_vector(out.force), out.normal_force, nullptr, nullptr, &stats);
      wall_flags[k] |= NeighborList::HistoryColumns::kLive;
      ++stats.wall_contacts;
    }
  }
};

// Base of contact laws written as one per-contact evaluation (see the top of this file): the
// batched compute() and the fused pass both call Law::evaluate.
template <class Law>
class ContactLaw : public ContactModel {
 public:
  void compute(ContactBatch &b, PetscReal dt) const final {
    const Law &law = static_cast<const Law &>(*this);
    const PairProperties *last = nullptr;
    typename Law::template Pair<PetscReal> constants{};
    for (std::size_t k = 0; k < b.size(); ++k) {
      if (b.pair[k] != last) constants = law.prepare(*b.pair[k]), last = b.pair[k];
      const ContactOutput<PetscReal> out =
          evaluate_contact(law, constants, b.normal[k], b.overlap[k], b.velocity[k],
                           b.effective_radius[k], b.effective_mass[k], &b.history[k].tangential, dt);
      b.force[k] = eigen_vector(out.force);
      b.normal_force[k] = out.normal_force;
      b.normal_stiffness[k] = out.normal_stiffness;
    }
  }
  void fused_pass(ContactPass &pass, PetscReal dt) const final {
    pass.run(static_cast<const Law &>(*this), dt);
  }
};

TALUS_LANES_END

}  // namespace talus::dem
