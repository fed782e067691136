// CSV output on rank 0 (see include/talus/io/csv.hpp).
#include "talus/io/csv.hpp"

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

namespace talus::io {

CsvWriter::~CsvWriter() {
  if (file_) std::fclose(file_);
}

PetscErrorCode CsvWriter::open(MPI_Comm comm, const std::string &path,
                               const std::vector<std::string> &columns, bool append) {
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  comm_ = comm;
  path_ = path;
  columns_ = columns.size();
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0) {
    file_ = std::fopen(path.c_str(), append ? "a" : "w");
    PetscCheck(file_, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "Cannot write %s (check -output_dir)",
               path.c_str());
    // Appending to a file that does not exist yet (a restart into a new -output_dir): header.
    if (append) std::fseek(file_, 0, SEEK_END);
    if (!append || std::ftell(file_) == 0) {
      for (std::size_t i = 0; i < columns.size(); ++i)
        std::fprintf(file_, "%s%s", i ? "," : "", columns[i].c_str());
      std::fprintf(file_, "\n");
    }
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

namespace {

// Rank 0: keeps the header and the rows of `path` up to `t_restart` in column `time_column`
// (rows are written with 17 digits, so the comparison with the checkpoint's time is exact);
// `error` names what is wrong, empty when all is well.
void truncate_after(const std::string &path, const std::string &header,
                    const std::string &time_column, PetscReal t_restart, std::string *error,
                    std::size_t *dropped) {
  std::ifstream in(path);
  if (!in) return;  // nothing to continue: the file is started afresh
  std::string first, line;
  std::getline(in, first);
  if (first.empty() && in.eof()) return;
  if (first != header) {
    *error = "has the columns [" + first + "], not [" + header + "]";
    return;
  }
  std::vector<std::string> names;
  std::stringstream split(header);
  for (std::string name; std::getline(split, name, ',');) names.push_back(name);
  const auto at = std::find(names.begin(), names.end(), time_column);
  const std::size_t column = static_cast<std::size_t>(at - names.begin());
  std::string kept = first + "\n";
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::stringstream cells(line);
    std::string cell;
    for (std::size_t c = 0; c <= column; ++c) std::getline(cells, cell, ',');
    if (std::strtod(cell.c_str(), nullptr) > t_restart) {
      ++*dropped;
      continue;
    }
    kept += line + "\n";
  }
  in.close();
  // Written to a temporary name and renamed: an interruption keeps the old file.
  const std::string partial = path + ".partial";
  std::ofstream out(partial, std::ios::trunc);
  out << kept;
  out.close();
  if (!out || std::rename(partial.c_str(), path.c_str()) != 0)
    *error = "could not be rewritten without its rows after the restart time";
}

}  // namespace

PetscErrorCode CsvWriter::resume(MPI_Comm comm, const std::string &path,
                                 const std::vector<std::string> &columns,
                                 const std::string &time_column, PetscReal t_restart) {
  PetscMPIInt rank;
  std::string header, error;
  std::size_t dropped = 0;
  PetscFunctionBeginUser;
  PetscCheck(std::find(columns.begin(), columns.end(), time_column) != columns.end(),
             PETSC_COMM_SELF, PETSC_ERR_PLIB, "CSV %s has no time column '%s'", path.c_str(),
             time_column.c_str());
  for (std::size_t i = 0; i < columns.size(); ++i) header += (i ? "," : "") + columns[i];
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0) truncate_after(path, header, time_column, t_restart, &error, &dropped);
  int failed = !error.empty();
  PetscCallMPI(MPI_Bcast(&failed, 1, MPI_INT, 0, comm));
  PetscCheck(!failed, comm, PETSC_ERR_FILE_UNEXPECTED,
             "The restarted run continues %s, but that file %s; move it away or restart into "
             "another -output_dir.",
             path.c_str(), error.c_str());
  if (dropped > 0)
    PetscCall(PetscPrintf(comm, "%s: dropped %zu rows after the restart time %.17g s (written "
                          "after the checkpoint by the interrupted run)\n",
                          path.c_str(), dropped, (double)t_restart));
  PetscCall(open(comm, path, columns, true));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CsvWriter::row(std::span<const PetscReal> values) {
  PetscFunctionBeginUser;
  PetscCheck(values.size() == columns_, PETSC_COMM_SELF, PETSC_ERR_PLIB,
             "CSV row for %s has %zu values but the header has %zu columns", path_.c_str(),
             values.size(), columns_);
  if (file_) {
    // std::to_chars with a precision writes what printf's %.17g does, character for character,
    // some ten times faster: fprintf was 6 % of the instructions of a 1000-sphere pour, which
    // writes a row of time_series.csv every step.
    char line[32 * 64];
    std::size_t n = 0;
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (n + 32 > sizeof line) std::fwrite(line, 1, n, file_), n = 0;
      if (i) line[n++] = ',';
      n = std::to_chars(line + n, line + sizeof line, (double)values[i], std::chars_format::general, 17).ptr - line;
    }
    line[n++] = '\n';
    std::fwrite(line, 1, n, file_);
    std::fflush(file_);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CsvWriter::close() {
  PetscFunctionBeginUser;
  if (file_) std::fclose(file_);
  file_ = nullptr;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode write_csv(MPI_Comm comm, const std::string &path,
                         const std::vector<std::string> &names,
                         const std::vector<std::vector<PetscReal>> &columns) {
  CsvWriter writer;
  PetscFunctionBeginUser;
  PetscCheck(names.size() == columns.size(), comm, PETSC_ERR_PLIB, "CSV %s: %zu names, %zu columns",
             path.c_str(), names.size(), columns.size());
  PetscCall(writer.open(comm, path, names));
  const std::size_t rows = columns.empty() ? 0 : columns[0].size();
  std::vector<PetscReal> row(columns.size());
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < columns.size(); ++c) row[c] = columns[c].at(r);
    PetscCall(writer.row(row));
  }
  PetscCall(writer.close());
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode make_directory(MPI_Comm comm, const std::string &dir) {
  PetscMPIInt rank;
  int failed = 0;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    failed = ec ? 1 : 0;
  }
  PetscCallMPI(MPI_Bcast(&failed, 1, MPI_INT, 0, comm));
  PetscCheck(!failed, comm, PETSC_ERR_FILE_OPEN,
             "Cannot create the output directory '%s' given by -output_dir", dir.c_str());
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace talus::io
