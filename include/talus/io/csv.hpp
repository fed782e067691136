// CSV files written by rank 0: time series (one row per step) and final profiles.
#pragma once
#include <petscsys.h>

#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include "talus/core/petsc_compat.hpp"

namespace talus::io {

// A CSV file open on rank 0 only; rows given on other ranks are ignored, so callers pass
// values that are already the same on every rank.
class CsvWriter {
 public:
  CsvWriter() = default;
  CsvWriter(const CsvWriter &) = delete;
  CsvWriter &operator=(const CsvWriter &) = delete;
  ~CsvWriter();

  // With `append` rows are added to an existing file without a new header.
  PetscErrorCode open(MPI_Comm comm, const std::string &path,
                      const std::vector<std::string> &columns, bool append = false);
  // A restarted run continuing the file of the run it restarts at time `t_restart`: the rows
  // whose column `time_column` is above t_restart (written by the interrupted run after its
  // checkpoint) are dropped first, so the series continues without duplicates; rows are
  // then appended. A missing file is started afresh (a restart into another -output_dir); a
  // file with another header is refused with a message. Collective.
  PetscErrorCode resume(MPI_Comm comm, const std::string &path,
                        const std::vector<std::string> &columns, const std::string &time_column,
                        PetscReal t_restart);
  PetscErrorCode row(std::span<const PetscReal> values);
  PetscErrorCode close();

 private:
  MPI_Comm comm_ = MPI_COMM_NULL;
  std::FILE *file_ = nullptr;
  std::size_t columns_ = 0;
  std::string path_;
};

// Writes a whole table at once (profiles, centre lines): columns of equal length.
PetscErrorCode write_csv(MPI_Comm comm, const std::string &path,
                         const std::vector<std::string> &names,
                         const std::vector<std::vector<PetscReal>> &columns);

// Creates `dir` (and parents) on rank 0; an error names the directory.
PetscErrorCode make_directory(MPI_Comm comm, const std::string &dir);

}  // namespace talus::io
