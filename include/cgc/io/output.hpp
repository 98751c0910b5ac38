#pragma once
// Result files written by rank 0, so that a run killed at any moment (SIGKILL included) leaves
// no file half written: CSV curves that grow row by row, each row in one write (whole rows
// only), and whole files (a finished CSV, a JSON summary) written beside and renamed into place
// (cgc/core/replace_file.hpp). Every failure names the file.
#include <petscsys.h>

#include <string>
#include <utility>
#include <vector>

namespace cgc::io {

// Creates `dir` and its parents (rank 0), collective.
PetscErrorCode make_directory(MPI_Comm comm, const std::string& dir);

// A CSV file that grows as a run goes on. open writes the header and `rows` (a resumed run's
// states) at once, in place of the file that was there; each row after it is appended in one
// write(2), so it is in the file as soon as row returns and whole or not at all after a kill.
class CsvFile {
public:
  CsvFile() = default;
  ~CsvFile();
  CsvFile(const CsvFile&) = delete;
  CsvFile& operator=(const CsvFile&) = delete;
  // Collective; the file lives on rank 0, other ranks ignore rows.
  PetscErrorCode open(MPI_Comm comm, const std::string& path, const std::string& header,
                      const std::vector<std::string>& rows = {});
  // Not collective. A row that does not fit (a full disk) is cut off again and fails.
  PetscErrorCode row(const std::string& line);

private:
  int fd_ = -1;
  long size_ = 0;  // bytes of whole rows in the file
  std::string path_;
};

// A CSV file written whole (header and rows), in place of the one there. Collective.
PetscErrorCode write_csv(MPI_Comm comm, const std::string& path, const std::string& header,
                         const std::vector<std::string>& rows);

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

// `text` as the whole file at path, in place of the one there. Collective.
PetscErrorCode write_text(MPI_Comm comm, const std::string& path, const std::string& text);

}  // namespace cgc::io
