// XDMF temporal collection (see include/talus/io/xdmf.hpp).
#include "talus/io/xdmf.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "talus/io/csv.hpp"

namespace talus::io::detail {

PetscErrorCode XdmfCollection::setup(MPI_Comm comm, const std::string &dir, const std::string &name) {
  PetscFunctionBeginUser;
  PetscCall(make_directory(comm, dir));
  dir_ = dir;
  path_ = dir + "/" + name + ".xmf";
  name_ = name;
  grids_.clear();
  PetscFunctionReturn(PETSC_SUCCESS);
}

void XdmfCollection::read_earlier(PetscInt before) {
  std::ifstream in(path_);
  // The snapshot grids are the lines from "   <Grid Name=\"<name>_<i>\"" (three spaces: the
  // top level of the collection, as add() writes them) to the next "   </Grid>".
  const std::string start = "   <Grid Name=\"" + name_ + "_", end = "   </Grid>";
  std::string line, text;
  PetscInt index = -1;
  while (std::getline(in, line)) {
    if (index < 0 && line.rfind(start, 0) == 0) {
      index = std::atoi(line.c_str() + start.size());
      text.clear();
    }
    if (index < 0) continue;
    text += line + "\n";
    if (line == end) {
      if (index < before && std::filesystem::exists(snapshot_path(index))) grids_[index] = text;
      index = -1;
    }
  }
}

PetscErrorCode XdmfCollection::add(MPI_Comm comm, PetscInt index, const std::string &grid) {
  PetscMPIInt rank;
  int failed = 0;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0 && grids_.empty() && index > 0) read_earlier(index);
  grids_[index] = grid;
  if (rank == 0) {
    const std::string temporary = path_ + ".tmp";
    {
      std::ofstream out(temporary, std::ios::trunc);
      out << "<?xml version=\"1.0\" ?>\n"
          << "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
          << "<Xdmf Version=\"2.0\">\n"
          << " <Domain>\n"
          << "  <Grid Name=\"" << xml_escape(name_)
          << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
      for (const auto &[i, text] : grids_) out << text;
      out << "  </Grid>\n"
          << " </Domain>\n"
          << "</Xdmf>\n";
      failed = out.good() ? 0 : 1;
    }
    std::error_code ec;
    if (!failed) std::filesystem::rename(temporary, path_, ec);
    if (ec) failed = 1;
  }
  PetscCallMPI(MPI_Bcast(&failed, 1, MPI_INT, 0, comm));
  PetscCheck(!failed, comm, PETSC_ERR_FILE_WRITE,
             "Cannot write %s (is the output directory writable and the disk not full?)",
             path_.c_str());
  PetscFunctionReturn(PETSC_SUCCESS);
}

std::string hdf5_item(const std::string &dimensions, const std::string &file,
                      const std::string &dataset) {
  return "<DataItem Dimensions=\"" + dimensions + "\" NumberType=\"Float\" Precision=\"" +
         std::to_string(sizeof(PetscReal)) + "\" Format=\"HDF\">" + xml_escape(file) + ":/" +
         xml_escape(dataset) + "</DataItem>";
}

std::string exact(PetscReal value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", static_cast<double>(value));
  return buffer;
}

std::string xml_escape(const std::string &text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace talus::io::detail
