#pragma once
// Result files written by rank 0: CSV curves that grow row by row (flushed, so an interrupted
// run keeps its rows) and small JSON summaries.
#include <petscsys.h>

#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace cgc::io {

// Creates `dir` and its parents (rank 0), collective.
PetscErrorCode make_directory(MPI_Comm comm, const std::string& dir);

class CsvFile {
public:
  CsvFile() = default;
  ~CsvFile();
  CsvFile(const CsvFile&) = delete;
  CsvFile& operator=(const CsvFile&) = delete;
  // Collective; the file lives on rank 0, other ranks ignore rows.
  PetscErrorCode open(MPI_Comm comm, const std::string& path, const std::string& header);
  PetscErrorCode row(const std::string& line);

private:
  FILE* file_ = nullptr;
};

// "1.5,2.25e-06,..." with 10 significant digits.
std::string csv_values(const std::vector<double>& values);

// A JSON object built member by member, in insertion order.
class Json {
public:
  Json& set(const std::string& key, double value);
  Json& set(const std::string& key, long value);
  Json& set(const std::string& key, const std::string& value);
  Json& set(const std::string& key, const Json& value);
  Json& set(const std::string& key, const std::vector<double>& values);
  std::string str(int indent = 0) const;

private:
  std::vector<std::pair<std::string, std::string>> members_;  // key, encoded value
};

PetscErrorCode write_text(MPI_Comm comm, const std::string& path, const std::string& text);

}  // namespace cgc::io
