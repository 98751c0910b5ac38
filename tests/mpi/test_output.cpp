// Result files as a killed or starved run leaves them: CSV rows whole or absent, whole files
// (JSON, a finished CSV) replaced at once.
#include <catch2/catch.hpp>

#include <sys/resource.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cgc/core/replace_file.hpp"
#include "cgc/io/output.hpp"

namespace {
std::string text_of(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream all;
  all << in.rdbuf();
  return all.str();
}

// A file name of this case and communicator size (the 1- and 2-rank runs may run side by side).
std::string scratch(const std::string& name) {
  int size;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  return "output_test_" + std::to_string(size) + "_" + name;
}
}  // namespace

TEST_CASE("a CSV file starts with its header and earlier rows in place of the file there, then grows row by row") {
  const std::string file = scratch("curve.csv");
  int rank;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  if (rank == 0) std::ofstream(file) << "a killed run's header\n1,2\n3,";
  MPI_Barrier(PETSC_COMM_WORLD);
  {
    cgc::io::CsvFile csv;
    REQUIRE(csv.open(PETSC_COMM_WORLD, file, "u,P", {"0,0", "1,-0.5"}) == 0);
    REQUIRE(csv.row(cgc::io::csv_values({2, 0.25})) == 0);
    if (rank == 0) CHECK(text_of(file) == "u,P\n0,0\n1,-0.5\n2,0.25\n");  // in the file before it is closed
  }
  REQUIRE(cgc::io::write_csv(PETSC_COMM_WORLD, file, "u,P", {"5,6"}) == 0);
  REQUIRE(cgc::io::write_text(PETSC_COMM_WORLD, scratch("summary.json"), "{}\n") == 0);
  if (rank == 0) {
    CHECK(text_of(file) == "u,P\n5,6\n");
    CHECK(text_of(scratch("summary.json")) == "{}\n");
    CHECK(!std::filesystem::exists(cgc::replacement_of(file)));
  }
}

TEST_CASE("a CSV row that does not fit (a full disk) is cut off again: the file keeps whole rows") {
  // RLIMIT_FSIZE stands for the full disk: a write past it is cut short, as on a full one.
  const std::string file = scratch("full.csv");
  int rank;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  cgc::io::CsvFile csv;
  REQUIRE(csv.open(PETSC_COMM_WORLD, file, "u,P", {"0,0"}) == 0);
  if (rank != 0) return;  // (rows live on rank 0)
  struct rlimit before;
  REQUIRE(getrlimit(RLIMIT_FSIZE, &before) == 0);
  struct rlimit small = before;
  small.rlim_cur = std::string("u,P\n0,0\n1,1\n12").size();  // the next row stops two bytes in
  auto sigxfsz = std::signal(SIGXFSZ, SIG_IGN);                // (else the write past it kills)
  REQUIRE(setrlimit(RLIMIT_FSIZE, &small) == 0);
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  const PetscErrorCode fits = csv.row("1,1"), cut = csv.row("12,34");
  PetscPopErrorHandler();
  REQUIRE(setrlimit(RLIMIT_FSIZE, &before) == 0);
  std::signal(SIGXFSZ, sigxfsz);
  CHECK(fits == 0);
  CHECK(cut != 0);
  CHECK(text_of(file) == "u,P\n0,0\n1,1\n");
  REQUIRE(csv.row("2,2") == 0);  // room again: the rows go on after the whole ones
  CHECK(text_of(file) == "u,P\n0,0\n1,1\n2,2\n");
}
