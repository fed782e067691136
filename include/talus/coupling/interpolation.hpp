// Fluid fields at particle positions, and the cell pressure gradient the pressure-gradient
// (buoyancy) force needs.
//
// Cell-centred fields (dof n, ghosted local vectors of a DMDA with the coupling's cell layout)
// are read at a point either
//   trilinear  from the 8 cell centres around it (second order); within half a cell of a
//              non-periodic side the bracket is clamped to the first cell centre, i.e. the
//              field is held constant there (no value beyond a wall is invented);
//   kernel     with the particle kernel's weights (void_fraction.hpp): the transpose of how the
//              particle's momentum is deposited, piecewise constant for the centre method.
// Option: -coupling_interpolation trilinear|kernel (default trilinear), used for the fluid
// velocity and the pressure gradient; the fluid fraction is always read with the kernel, the
// same weights that made it.
//
// Pressure gradient at cell centres, consistent with the fluid's face momentum balance
// (flow/fluid.hpp, FaceCoefficients in flow/pressure.hpp). Along axis d the fluid solves, on the
// face f between cells L and R (h the spacing), per unit fluid volume,
//   (p_R - p_L) / h = R_f + (X_L + X_R) / 2,   X_c = S_c / eps_c,
// X_c the exchange (momentum source S, component d) per fluid volume of the half cell of c
// beside the face, R_f every other term (gravity, inertia, viscous stress, and the transient
// drag D_f (u^n - u^{n+1}), zero at steady state), taken uniform over the face's control volume.
// It is the sum of the balances of the face's two half cells, p_f - p_L = (h/2) (R_f + X_L) and
// p_R - p_f = (h/2) (R_f + X_R), which give the pressure on the face
//   p_f = (p_L + p_R) / 2 + (h/4) (X_L - X_R),
// and the gradient of cell i is the mean of its two half cells', (p_f,hi - p_f,lo) / h:
//   g_i = (p_{i+1} - p_{i-1}) / 2h + (2 X_i - X_{i-1} - X_{i+1}) / 4 = X_i + (R_lo + R_hi) / 2.
// Where X is uniform this is the central difference; at a porosity step it keeps each cell's
// drag in the cell: in the end cell of a bed (packed, X_b, next to clear liquid, X = 0; R = 0)
// the central difference read (X_b + X_b / 2) / 2 = 3/4 of the packing's gradient X_b, because
// the face drop between a packed and a clear cell lies in its packed half; g_i reads X_b
// (tests/cases/coupling.cmake, packed_bed_end_cells). Next to a non-periodic side (no face
// balance there) the cell takes its inner half cell's, 2 (p_f - p_i) / (m h) on the side m = +-1,
// = (p_1 - p_0) / h + (X_0 - X_1) / 2 at the low wall. So a hydrostatic (linear) pressure has
// its exact gradient in every cell and buoyancy is exact up to the walls. Flat axes: zero.
// Without a source (nullptr: S = 0) it is the plain central / one-sided difference.
// Covered by tests/unit/coupling_interpolation_test.cpp.
#pragma once
#include <petscdmda.h>

#include <span>
#include <string>
#include <vector>

#include "talus/coupling/cell_layout.hpp"

namespace talus::coupling {

enum class Interpolation { trilinear, kernel };
const std::vector<std::string> &interpolation_names();  // in enum order

// out[p * ncomp + c] = the trilinear value of component c of `local` at x_p.
PetscErrorCode interpolate_trilinear(const CellLayout &layout, Vec local, PetscInt ncomp,
                                     std::span<const Vec3> positions, std::span<PetscReal> out);

// Gradient (dof 3 global vector `gradient` of a DMDA with the layout) of the cell pressure given
// as a ghosted local vector of layout.dm, with the fluid's momentum source S (dof 3 ghosted
// local vector of that DMDA, the one the step that made the pressure took; nullptr: none) and
// the fluid fraction (ghosted local vector of layout.dm; may be nullptr without S).
PetscErrorCode cell_pressure_gradient(const CellLayout &layout, Vec pressure_local,
                                      Vec fluid_fraction_local, Vec source_local, Vec gradient);

}  // namespace talus::coupling
