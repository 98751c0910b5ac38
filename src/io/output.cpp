#include "cgc/io/output.hpp"

#include <cmath>
#include <filesystem>
#include <system_error>

namespace cgc::io {

namespace {
PetscErrorCode is_root(MPI_Comm comm, bool* root) {
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  *root = rank == 0;
  PetscFunctionReturn(0);
}

std::string number(double x) {
  if (!std::isfinite(x)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}
}  // namespace

PetscErrorCode make_directory(MPI_Comm comm, const std::string& dir) {
  int ok = 1;
  bool root;
  PetscFunctionBeginUser;
  PetscCall(is_root(comm, &root));
  if (root) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    ok = !ec;
  }
  PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, comm));
  PetscCheck(ok, comm, PETSC_ERR_FILE_OPEN, "cannot create the output directory %s", dir.c_str());
  PetscFunctionReturn(0);
}

CsvFile::~CsvFile() {
  if (file_) std::fclose(file_);
}

PetscErrorCode CsvFile::open(MPI_Comm comm, const std::string& path, const std::string& header) {
  int ok = 1;
  bool root;
  PetscFunctionBeginUser;
  PetscCall(is_root(comm, &root));
  if (root) {
    file_ = std::fopen(path.c_str(), "w");
    ok = file_ != nullptr && std::fprintf(file_, "%s\n", header.c_str()) >= 0;
  }
  PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, comm));
  PetscCheck(ok, comm, PETSC_ERR_FILE_OPEN, "cannot write %s", path.c_str());
  PetscFunctionReturn(0);
}

PetscErrorCode CsvFile::row(const std::string& line) {
  PetscFunctionBeginUser;
  if (file_)
    PetscCheck(std::fprintf(file_, "%s\n", line.c_str()) >= 0 && std::fflush(file_) == 0, PETSC_COMM_SELF,
               PETSC_ERR_FILE_WRITE, "cannot write a row of a CSV file");
  PetscFunctionReturn(0);
}

std::string csv_values(const std::vector<double>& values) {
  std::string out;
  for (size_t i = 0; i < values.size(); ++i) out += (i ? "," : "") + number(values[i]);
  return out;
}

Json& Json::set(const std::string& key, double value) {
  members_.emplace_back(key, number(value));
  return *this;
}
Json& Json::set(const std::string& key, long value) {
  members_.emplace_back(key, std::to_string(value));
  return *this;
}
Json& Json::set(const std::string& key, const std::string& value) {
  members_.emplace_back(key, quoted(value));
  return *this;
}
Json& Json::set(const std::string& key, const Json& value) {
  members_.emplace_back(key, value.str());
  return *this;
}
Json& Json::set(const std::string& key, const std::vector<double>& values) {
  std::string s = "[";
  for (size_t i = 0; i < values.size(); ++i) s += (i ? ", " : "") + number(values[i]);
  members_.emplace_back(key, s + "]");
  return *this;
}

std::string Json::str(int indent) const {
  const std::string pad(indent + 2, ' ');
  std::string out = "{\n";
  for (size_t i = 0; i < members_.size(); ++i) {
    const auto& [key, value] = members_[i];
    std::string v;  // nested objects were encoded unindented: indent their inner lines
    for (char c : value) v += c == '\n' ? "\n" + pad : std::string(1, c);
    out += pad + quoted(key) + ": " + v + (i + 1 < members_.size() ? ",\n" : "\n");
  }
  return out + std::string(indent, ' ') + "}";
}

PetscErrorCode write_text(MPI_Comm comm, const std::string& path, const std::string& text) {
  int ok = 1;
  bool root;
  PetscFunctionBeginUser;
  PetscCall(is_root(comm, &root));
  if (root) {
    FILE* f = std::fopen(path.c_str(), "w");
    ok = f != nullptr && std::fputs(text.c_str(), f) >= 0;
    if (f) ok = std::fclose(f) == 0 && ok;
  }
  PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, comm));
  PetscCheck(ok, comm, PETSC_ERR_FILE_OPEN, "cannot write %s", path.c_str());
  PetscFunctionReturn(0);
}

}  // namespace cgc::io
