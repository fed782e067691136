// Body records for migration, ghosts and checkpoints (see include/talus/parallel/body_rows.hpp).
#include "talus/parallel/body_rows.hpp"

#include <cstring>

namespace talus::parallel {

std::size_t body_row_bytes(dem::Bodies &bodies) {
  std::size_t bytes = 0;
  bodies.for_each_field([&](auto &column) { bytes += sizeof(column[0]); });
  return bytes;
}

void pack_body_rows(dem::Bodies &bodies, std::span<const PetscInt> rows, std::byte *out) {
  for (PetscInt r : rows)
    bodies.for_each_field([&](auto &column) {
      std::memcpy(out, &column[r], sizeof(column[r]));
      out += sizeof(column[r]);
    });
}

void unpack_body_row(dem::Bodies &bodies, PetscInt row, const std::byte *in) {
  bodies.for_each_field([&](auto &column) {
    std::memcpy(static_cast<void *>(&column[row]), in, sizeof(column[row]));
    in += sizeof(column[row]);
  });
}

PetscErrorCode append_owned_rows(dem::ParticleStore &store, std::span<const std::byte> records,
                                 PetscInt count) {
  PetscFunctionBeginUser;
  const std::size_t bytes = body_row_bytes(store.bodies());
  for (PetscInt k = 0; k < count; ++k)
    PetscCall(store.append_owned_row(
        [&](dem::Bodies &bodies, PetscInt row) { unpack_body_row(bodies, row, records.data() + k * bytes); }));
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace talus::parallel
