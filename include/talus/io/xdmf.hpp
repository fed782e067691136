// The XDMF temporal collection shared by the field and point writers (used inside io only).
//
// Each snapshot is one HDF5 file written by all ranks; the .xmf next to it lists every snapshot
// written so far as one <Grid> of a temporal collection, so ParaView opens the whole series from
// one file without plugins. Rank 0 rewrites the .xmf after each snapshot, to a temporary name
// first and then renamed, so a reader (or a run killed mid-write) never sees half a file.
// Covered by tests/mpi/io_fields_test.cpp and tests/mpi/io_points_test.cpp; the continued
// collection of a restart by tests/cases/restart.cmake (RestartCheck.BitIdentical compares the
// .xmf files).
#pragma once
#include <petscsys.h>

#include <map>
#include <string>

#include "talus/core/petsc_compat.hpp"

namespace talus::io::detail {

// A series of snapshots `dir/name_<index>.h5` listed by `dir/name.xmf`.
class XdmfCollection {
 public:
  // Creates `dir` if needed (collective on comm) and forgets earlier snapshots; `name` is the
  // collection's name shown by ParaView and the stem of the file names.
  PetscErrorCode setup(MPI_Comm comm, const std::string &dir, const std::string &name);
  // Adds (or, for an index written again, replaces) one snapshot; `grid` is a complete
  // <Grid GridType="Uniform"> element, <Time> included. Rank 0 then rewrites the file.
  // A collection whose first snapshot is not index 0 continues a restarted run: the grids of
  // the earlier snapshots are taken back from the .xmf there (those below `index` whose HDF5
  // file is present; later ones, written by the interrupted run after its checkpoint, are
  // dropped), so the collection lists the whole run.
  PetscErrorCode add(MPI_Comm comm, PetscInt index, const std::string &grid);
  const std::string &path() const { return path_; }
  const std::string &name() const { return name_; }
  // The snapshot's HDF5 file name as the .xmf refers to it (relative), and its path.
  std::string snapshot_file(PetscInt index) const { return name_ + "_" + std::to_string(index) + ".h5"; }
  std::string snapshot_path(PetscInt index) const { return dir_ + "/" + snapshot_file(index); }

 private:
  std::string dir_;
  std::string path_;
  std::string name_;
  // Rank 0: the grids of snapshots 0..before-1 listed by an existing .xmf.
  void read_earlier(PetscInt before);

  std::map<PetscInt, std::string> grids_;
};

// `<DataItem ...>file:/dataset</DataItem>` for a dataset of PetscReal values.
std::string hdf5_item(const std::string &dimensions, const std::string &file,
                      const std::string &dataset);
// A real number printed so that reading it back gives the same double.
std::string exact(PetscReal value);
// Escapes the characters XML does not allow in attribute values.
std::string xml_escape(const std::string &text);

}  // namespace talus::io::detail
