#include "cgc/io/output.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "cgc/core/replace_file.hpp"

namespace cgc::io {

namespace {
PetscErrorCode is_root(MPI_Comm comm, bool* root) {
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  *root = rank == 0;
  PetscFunctionReturn(0);
}

// Rank 0's errno for the file (0: written) on every rank; a failure names the file and why.
PetscErrorCode check_written(MPI_Comm comm, int error, const char* what, const std::string& path) {
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Bcast(&error, 1, MPI_INT, 0, comm));
  PetscCheck(error == 0, comm, PETSC_ERR_FILE_WRITE, "cannot %s %s: %s", what, path.c_str(), std::strerror(error));
  PetscFunctionReturn(0);
}

int error_or(bool ok) { return ok ? 0 : errno ? errno : EIO; }

std::string lines(const std::string& header, const std::vector<std::string>& rows) {
  std::string text = header + "\n";
  for (const std::string& r : rows) text += r + "\n";
  return text;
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
  int error = 0;
  bool root;
  PetscFunctionBeginUser;
  PetscCall(is_root(comm, &root));
  if (root) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    error = ec.value();
  }
  PetscCall(check_written(comm, error, "create the output directory", dir));
  PetscFunctionReturn(0);
}

CsvFile::~CsvFile() {
  if (fd_ >= 0) ::close(fd_);
}

PetscErrorCode CsvFile::open(MPI_Comm comm, const std::string& path, const std::string& header,
                             const std::vector<std::string>& rows) {
  int error = 0;
  bool root;
  PetscFunctionBeginUser;
  PetscCall(is_root(comm, &root));
  if (root) {
    const std::string text = lines(header, rows);
    if (replace_file(path, text)) fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    error = error_or(fd_ >= 0);
    size_ = static_cast<long>(text.size());
    path_ = path;
  }
  PetscCall(check_written(comm, error, "write", path));
  PetscFunctionReturn(0);
}

PetscErrorCode CsvFile::row(const std::string& line) {
  PetscFunctionBeginUser;
  if (fd_ < 0) PetscFunctionReturn(0);
  const std::string text = line + "\n";
  ssize_t n;
  do n = ::write(fd_, text.data(), text.size());
  while (n < 0 && errno == EINTR);
  const bool whole = n == static_cast<ssize_t>(text.size());
  const int error = whole ? 0 : n < 0 ? errno : ENOSPC;  // (a short write: the disk is full)
  if (!whole && n > 0) (void)!::ftruncate(fd_, size_);  // the part that fitted is no row
  if (whole) size_ += n;
  PetscCheck(whole, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "cannot write a row of %s: %s", path_.c_str(),
             std::strerror(error));
  PetscFunctionReturn(0);
}

PetscErrorCode write_csv(MPI_Comm comm, const std::string& path, const std::string& header,
                         const std::vector<std::string>& rows) {
  PetscFunctionBeginUser;
  PetscCall(write_text(comm, path, lines(header, rows)));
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
  int error = 0;
  bool root;
  PetscFunctionBeginUser;
  PetscCall(is_root(comm, &root));
  if (root) error = error_or(replace_file(path, text));
  PetscCall(check_written(comm, error, "write", path));
  PetscFunctionReturn(0);
}

}  // namespace cgc::io
