// A whole file replaced at once: the new bytes or the old file, never a mixture, and no
// temporary left behind either way.
#include <catch2/catch.hpp>

#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cgc/core/replace_file.hpp"

namespace {
namespace fs = std::filesystem;

std::string text_of(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream all;
  all << in.rdbuf();
  return all.str();
}

struct Scratch {
  fs::path dir;
  Scratch() {
    std::string pattern = (fs::temp_directory_path() / "cgc_replace_XXXXXX").string();
    REQUIRE(mkdtemp(pattern.data()) != nullptr);
    dir = pattern;
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};
}  // namespace

TEST_CASE("replace_file puts the new bytes in place of the old file and leaves no temporary", "[replace_file]") {
  Scratch s;
  const fs::path file = s.dir / "summary.json";
  std::ofstream(file) << "an older and longer text than the new one\n";
  const std::string bytes("{\n  \"a\": 1\n}\n\0binary", 20);
  REQUIRE(cgc::replace_file(file.string(), bytes));
  CHECK(text_of(file) == bytes);
  CHECK(!fs::exists(cgc::replacement_of(file.string())));
  CHECK(fs::path(cgc::replacement_of(file.string())).parent_path() == file.parent_path());  // (rename stays in one file system)
}

TEST_CASE("replace_file that cannot write keeps the old file and removes its temporary", "[replace_file]") {
  Scratch s;
  // Into a directory that is not there: nothing is created.
  CHECK(!cgc::replace_file((s.dir / "missing" / "curve.csv").string(), "u,P\n"));
  CHECK(!fs::exists(s.dir / "missing"));
  // Over a directory (the rename fails after the temporary was written): the directory stays,
  // the temporary goes.
  const fs::path taken = s.dir / "taken";
  fs::create_directory(taken);
  std::ofstream(taken / "inside") << "kept";
  CHECK(!cgc::replace_file(taken.string(), "u,P\n"));
  CHECK(text_of(taken / "inside") == "kept");
  CHECK(!fs::exists(cgc::replacement_of(taken.string())));
  // A writer that made no temporary has nothing to rename.
  CHECK(!cgc::finish_replacing((s.dir / "fields.h5").string()));
  CHECK(!fs::exists(s.dir / "fields.h5"));
}
