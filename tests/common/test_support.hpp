// Helpers shared by the test programs: reading CSV outputs of a case run, finding data files.
#pragma once
#include <petscsys.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace talus::test {

// The output directory of the case run this check belongs to (set by talus_add_case).
inline std::string case_output_dir() {
  const char *dir = std::getenv("TALUS_OUTPUT");
  if (!dir) throw std::runtime_error("TALUS_OUTPUT is not set: run this check through ctest");
  return dir;
}

inline std::string source_dir() { return TALUS_SOURCE_DIR; }

// Runs `f` (returning a PetscErrorCode) with PETSc's error printing silenced, for tests that
// expect an error; returns the error code.
template <class F>
PetscErrorCode quietly(F f) {
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  const PetscErrorCode ierr = f();
  PetscPopErrorHandler();
  return ierr;
}

// A CSV file with a header line, as columns by name. Lines starting with '#' are comments.
inline std::map<std::string, std::vector<double>> read_csv(const std::string &path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::string line;
  std::vector<std::string> names;
  while (std::getline(in, line) && (line.empty() || line[0] == '#')) {
  }
  std::stringstream header(line);
  for (std::string name; std::getline(header, name, ',');) names.push_back(name);
  std::map<std::string, std::vector<double>> columns;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream fields(line);
    std::string field;
    for (std::size_t i = 0; i < names.size() && std::getline(fields, field, ','); ++i)
      columns[names[i]].push_back(std::stod(field));
  }
  return columns;
}

// The time series of a run directory, keeping only the rows of the last run: a restarted run
// appends its rows to the time series it finds, so a directory written by restarts only
// (another rank count, or a test run again) holds earlier runs too; their rows end where the
// step stops increasing.
inline std::map<std::string, std::vector<double>> read_last_series(const std::string &dir) {
  auto t = read_csv(dir + "/time_series.csv");
  const auto &step = t.at("step");
  std::size_t first = 0;
  for (std::size_t k = 1; k < step.size(); ++k)
    if (step[k] <= step[k - 1]) first = k;
  if (first > 0)
    for (auto &[name, column] : t) column.erase(column.begin(), column.begin() + static_cast<std::ptrdiff_t>(first));
  return t;
}

}  // namespace talus::test
