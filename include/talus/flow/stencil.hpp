// Index arithmetic on the staggered grid, shared by the flow operators and the turbulence
// models. A point is an (i, j, k) index; `shifted(p, d, s)` moves it by s along axis d. Views
// wrap PETSc's ghosted DMDA arrays (a[k][j][i]) so operators can be written once for all three
// velocity components and all three directions: the face p of component c lies between cells
// p - e_c and p.
#pragma once
#include <petscdmda.h>

#include <array>

#include "talus/core/petsc_compat.hpp"

namespace talus::flow {

using Index = std::array<PetscInt, 3>;

inline Index shifted(Index p, int d, PetscInt s) {
  p[d] += s;
  return p;
}

struct View {
  PetscScalar ***a = nullptr;
  PetscScalar &operator()(const Index &p) const { return a[p[2]][p[1]][p[0]]; }
};

// A half-open box of indices [lo, hi).
struct Box {
  Index lo{0, 0, 0}, hi{0, 0, 0};
  bool empty() const { return lo[0] >= hi[0] || lo[1] >= hi[1] || lo[2] >= hi[2]; }
};

template <class F>
void for_each(const Box &b, F &&f) {
  for (PetscInt k = b.lo[2]; k < b.hi[2]; ++k)
    for (PetscInt j = b.lo[1]; j < b.hi[1]; ++j)
      for (PetscInt i = b.lo[0]; i < b.hi[0]; ++i) f(Index{i, j, k});
}

// The owned part of a DMDA as a box.
inline PetscErrorCode owned_box(DM dm, Box *box) {
  PetscInt m[3];
  PetscFunctionBeginUser;
  PetscCall(DMDAGetCorners(dm, &box->lo[0], &box->lo[1], &box->lo[2], &m[0], &m[1], &m[2]));
  for (int d = 0; d < 3; ++d) box->hi[d] = box->lo[d] + m[d];
  PetscFunctionReturn(PETSC_SUCCESS);
}

// Strain rate S_cd = (du_c/dx_d + du_d/dx_c) / 2 at cell q. Diagonal terms are face
// differences at the cell centre; off-diagonal terms are averages of the four edge values
// around the cell in the c-d plane. `active[d]` is false on a flat (one-cell) axis.
inline void strain_rate(const std::array<View, 3> &u, const Index &q,
                        const std::array<PetscReal, 3> &h, const std::array<bool, 3> &active,
                        PetscReal S[3][3]) {
  for (int c = 0; c < 3; ++c)
    for (int d = 0; d < 3; ++d) S[c][d] = 0.0;
  for (int c = 0; c < 3; ++c) {
    if (!active[c]) continue;
    S[c][c] = (u[c](shifted(q, c, 1)) - u[c](q)) / h[c];
  }
  // Edge value above face p (component c) in direction d.
  auto edge = [&](int c, int d, const Index &p) {
    const Index pd = shifted(p, d, 1);
    return 0.5 * ((u[c](pd) - u[c](p)) / h[d] + (u[d](pd) - u[d](shifted(pd, c, -1))) / h[c]);
  };
  for (int c = 0; c < 3; ++c) {
    for (int d = c + 1; d < 3; ++d) {
      PetscReal s = 0.0;
      if (active[d]) {
        const Index qc = shifted(q, c, 1);
        s = 0.25 * (edge(c, d, q) + edge(c, d, qc) + edge(c, d, shifted(q, d, -1)) +
                    edge(c, d, shifted(qc, d, -1)));
      }
      S[c][d] = S[d][c] = s;
    }
  }
}

}  // namespace talus::flow
