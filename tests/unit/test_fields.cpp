// The HDF5 + XDMF field writer: every dataset read back bit for bit, the XDMF index consistent
// with the HDF5 file, input and I/O errors reported.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>

#include "cgc/io/fields.hpp"

namespace {

namespace fs = std::filesystem;
using States = std::vector<std::pair<double, cgc::mesh::FieldMesh>>;

// A fresh directory under the system temp dir, removed afterwards unless CGC_KEEP_TEST_OUTPUT is
// set (then its path is printed, for inspecting the files by hand).
class TempDir {
public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "cgc_fields_XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("cannot create a temp dir " + pattern);
    path_ = pattern;
  }
  ~TempDir() {
    if (std::getenv("CGC_KEEP_TEST_OUTPUT")) {
      std::cout << "test_fields output kept in " << path_ << "\n";
      return;
    }
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const std::string& name) const { return (path_ / name).string(); }

private:
  fs::path path_;
};

// Values with full 53-bit mantissas (no short decimal form), distinct per index and offset, so an
// exact comparison catches any conversion, truncation or misplaced entry.
std::vector<double> irrational(std::size_t n, double offset) {
  std::vector<double> v(n);
  for (std::size_t k = 0; k < n; ++k) v[k] = std::sqrt(offset + 2.0 + static_cast<double>(k)) - 1.5;
  return v;
}

// Two quads side by side in the (r, z) plane, nodes 0..2 at z = 0 and 3..5 at z = 1.
cgc::mesh::FieldMesh quad_mesh(double offset) {
  cgc::mesh::FieldMesh m;
  m.dim = 2;
  m.coords = {0, 0, 1, 0, 2, 0, 0, 1, 1, 1, 2, 1};
  const std::vector<double> shift = irrational(12, offset + 100.0);
  for (std::size_t k = 0; k < 12; ++k) m.coords[k] += 0.01 * shift[k];
  m.cells = {0, 1, 4, 3, 1, 2, 5, 4};
  m.point_fields = {{"u", 2, irrational(12, offset)}, {"p", 1, irrational(6, offset + 20.0)}};
  m.cell_fields = {{"sigma", 9, irrational(18, offset + 40.0)},
                   {"J", 1, irrational(2, offset + 60.0)},
                   {"m4", 4, irrational(8, offset + 80.0)}};
  return m;
}

// The unit cube as one hexahedron in VTK order.
cgc::mesh::FieldMesh hex_mesh() {
  cgc::mesh::FieldMesh m;
  m.dim = 3;
  m.coords = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1};
  m.cells = {0, 1, 2, 3, 4, 5, 6, 7};
  m.point_fields = {{"u", 3, irrational(24, 7.0)}};
  m.cell_fields = {{"sigma", 9, irrational(9, 9.0)}, {"s6", 6, irrational(6, 11.0)}, {"J", 1, {0.75}}};
  return m;
}

// Expected stored array: `components` per entity, 2 widened to 3 by zeros.
std::vector<double> padded(const std::vector<double>& v, std::size_t from) {
  const std::size_t to = from == 2 ? 3 : from;
  std::vector<double> out;
  for (std::size_t e = 0; e < v.size() / from; ++e) {
    for (std::size_t c = 0; c < from; ++c) out.push_back(v[e * from + c]);
    for (std::size_t c = from; c < to; ++c) out.push_back(0.0);
  }
  return out;
}

std::vector<std::size_t> shape(std::size_t count, int components) {
  if (components == 1) return {count};
  return {count, static_cast<std::size_t>(components == 2 ? 3 : components)};
}

void check_dataset(const std::string& h5, const std::string& path, const std::vector<std::size_t>& dims,
                   const std::vector<double>& values) {
  CAPTURE(path);
  const cgc::io::H5Array a = cgc::io::read_h5_dataset(h5, path);
  CHECK(a.shape == dims);
  CHECK(a.values == values);  // exact: doubles stored as IEEE binary64, ints converted exactly
}

void check_state(const std::string& h5, std::size_t i, double value, const cgc::mesh::FieldMesh& m) {
  const std::string g = "/state_" + std::to_string(i);
  const std::size_t npe = m.dim == 2 ? 4 : 8, nn = m.coords.size() / m.dim, nc = m.cells.size() / npe;
  CHECK(cgc::io::read_h5_attribute(h5, g, "time") == std::vector<double>{value});
  CHECK(cgc::io::read_h5_attribute(h5, g, "dim") == std::vector<double>{double(m.dim)});
  std::vector<double> xyz = m.coords;
  if (m.dim == 2) xyz = padded(m.coords, 2);  // (r, z) -> (r, z, 0)
  check_dataset(h5, g + "/geometry", {nn, 3}, xyz);
  check_dataset(h5, g + "/topology", {nc, npe}, std::vector<double>(m.cells.begin(), m.cells.end()));
  for (const auto& f : m.point_fields)
    check_dataset(h5, g + "/point/" + f.name, shape(nn, f.components), padded(f.values, f.components));
  for (const auto& f : m.cell_fields)
    check_dataset(h5, g + "/cell/" + f.name, shape(nc, f.components), padded(f.values, f.components));
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t occurrences(const std::string& text, const std::string& word) {
  std::size_t n = 0;
  for (std::size_t at = text.find(word); at != std::string::npos; at = text.find(word, at + 1)) ++n;
  return n;
}

std::string dims_text(const std::vector<std::size_t>& dims) {
  std::string s;
  for (std::size_t d : dims) s += (s.empty() ? "" : " ") + std::to_string(d);
  return s;
}

// Every DataItem names "<h5 file name>:<dataset>" with the dataset's shape; returns their count.
int check_data_items(const std::string& xmf_text, const std::string& h5) {
  const std::regex item(R"re(<DataItem Dimensions="([^"]*)" NumberType="(\w+)" Precision="(\d)" )re"
                        R"re(Format="HDF">([^:<]*):([^<]*)</DataItem>)re");
  int count = 0;
  for (std::sregex_iterator it(xmf_text.begin(), xmf_text.end(), item), end; it != end; ++it, ++count) {
    const std::smatch& m = *it;
    CAPTURE(m.str(0));
    CHECK(m.str(4) == fs::path(h5).filename().string());
    const bool topology = m.str(5).find("/topology") != std::string::npos;
    CHECK(m.str(2) == (topology ? "Int" : "Float"));
    CHECK(m.str(3) == (topology ? "4" : "8"));
    CHECK(m.str(1) == dims_text(cgc::io::read_h5_dataset(h5, m.str(5)).shape));
  }
  return count;
}

const char* attribute_type(int components) {
  switch (components) {
    case 1: return "Scalar";
    case 2:
    case 3: return "Vector";
    case 6: return "Tensor6";
    case 9: return "Tensor";
    default: return "Matrix";
  }
}

// The grid of state i: its time, topology, and one attribute per field pointing at its dataset.
void check_grid(const std::string& xmf_text, std::size_t i, double value, const cgc::mesh::FieldMesh& m) {
  const std::string g = "state_" + std::to_string(i);
  const std::size_t begin = xmf_text.find("<Grid Name=\"" + g + "\" GridType=\"Uniform\">");
  REQUIRE(begin != std::string::npos);
  const std::string grid = xmf_text.substr(begin, xmf_text.find("</Grid>", begin) - begin);
  std::smatch time;
  REQUIRE(std::regex_search(grid, time, std::regex(R"re(<Time Value="([^"]*)"/>)re")));
  CHECK(std::strtod(time.str(1).c_str(), nullptr) == value);  // %.17g round-trips exactly
  const std::size_t npe = m.dim == 2 ? 4 : 8;
  CHECK(grid.find(std::string("TopologyType=\"") + (m.dim == 2 ? "Quadrilateral" : "Hexahedron") +
                  "\" NumberOfElements=\"" + std::to_string(m.cells.size() / npe) + "\"") != std::string::npos);
  CHECK(grid.find("<Geometry GeometryType=\"XYZ\">") != std::string::npos);
  auto check_attributes = [&](const std::vector<cgc::mesh::Field>& fields, const std::string& center,
                              const std::string& group) {
    for (const auto& f : fields) {
      CAPTURE(f.name);
      const std::regex attr("<Attribute Name=\"" + f.name + "\" AttributeType=\"" + attribute_type(f.components) +
                            "\" Center=\"" + center + "\">\\s*<DataItem[^>]*>[^:<]*:/" + g + "/" + group + "/" +
                            f.name + "</DataItem>\\s*</Attribute>");
      CHECK(std::regex_search(grid, attr));
    }
  };
  check_attributes(m.point_fields, "Node", "point");
  check_attributes(m.cell_fields, "Cell", "cell");
  CHECK(occurrences(grid, "<Attribute ") == m.point_fields.size() + m.cell_fields.size());
}

void check_files(const std::string& base, const States& states) {
  const std::string h5 = base + ".h5", xmf_text = read_text(base + ".xmf");
  std::size_t items = 0;
  for (std::size_t i = 0; i < states.size(); ++i) {
    check_state(h5, i, states[i].first, states[i].second);
    check_grid(xmf_text, i, states[i].first, states[i].second);
    items += 2 + states[i].second.point_fields.size() + states[i].second.cell_fields.size();
  }
  CHECK(check_data_items(xmf_text, h5) == static_cast<int>(items));
  CHECK(xmf_text.find("CollectionType=\"Temporal\"") != std::string::npos);
  CHECK(occurrences(xmf_text, "GridType=\"Uniform\"") == states.size());
}

}  // namespace

TEST_CASE("fields: quad states and a hex read back exactly, XDMF consistent", "[fields]") {
  const TempDir dir;
  SECTION("two states of a 2x1 quad mesh") {
    States states = {{0.0, quad_mesh(0.0)}, {0.25, quad_mesh(1.0)}};
    states[1].second.cell_fields.pop_back();  // meshes and field sets may differ between states
    const std::string base = dir.file("quads");
    cgc::io::write_xdmf(base, states);
    check_files(base, states);
  }
  SECTION("one hexahedron") {
    const States states = {{std::sqrt(2.0), hex_mesh()}};
    const std::string base = dir.file("hex");
    cgc::io::write_xdmf(base, states);
    check_files(base, states);
  }
}

TEST_CASE("fields: I/O errors name the file", "[fields]") {
  const std::string base = "/nonexistent_cgc_dir/sub/out";
  REQUIRE_THROWS_WITH(cgc::io::write_xdmf(base, {{0.0, quad_mesh(0.0)}}), Catch::Contains(base + ".h5"));
  REQUIRE_THROWS_AS(cgc::io::write_xdmf(base, {{0.0, quad_mesh(0.0)}}), std::runtime_error);
  REQUIRE_THROWS_WITH(cgc::io::read_h5_dataset(base + ".h5", "/state_0/geometry"), Catch::Contains(base + ".h5"));

  const TempDir dir;
  const std::string good = dir.file("good");
  cgc::io::write_xdmf(good, {{0.0, quad_mesh(0.0)}});
  REQUIRE_THROWS_WITH(cgc::io::read_h5_dataset(good + ".h5", "/state_0/cell/nothing"),
                      Catch::Contains("/state_0/cell/nothing") && Catch::Contains(good + ".h5"));
  REQUIRE_THROWS_WITH(cgc::io::read_h5_attribute(good + ".h5", "/state_0", "nothing"),
                      Catch::Contains("nothing") && Catch::Contains(good + ".h5"));
  // Not an HDF5 file: the .xmf text.
  REQUIRE_THROWS_WITH(cgc::io::read_h5_dataset(good + ".xmf", "/state_0/geometry"), Catch::Contains(good + ".xmf"));
}

TEST_CASE("fields: inconsistent input is rejected before any file is written", "[fields]") {
  const TempDir dir;
  const std::string base = dir.file("bad");
  auto rejected = [&](const States& states, const std::string& member) {
    CAPTURE(member);
    REQUIRE_THROWS_WITH(cgc::io::write_xdmf(base, states), Catch::Contains(member));
    REQUIRE_THROWS_AS(cgc::io::write_xdmf(base, states), std::invalid_argument);
    CHECK_FALSE(fs::exists(base + ".h5"));
    CHECK_FALSE(fs::exists(base + ".xmf"));
  };
  const cgc::mesh::FieldMesh ok = quad_mesh(0.0);
  rejected({}, "states");
  rejected({{1.0, ok}, {1.0, ok}}, "states[1] value");
  rejected({{std::nan(""), ok}}, "states[0] value");
  cgc::mesh::FieldMesh m = ok;
  m.dim = 4;
  rejected({{0.0, m}}, "dim");
  m = ok;
  m.coords.pop_back();
  rejected({{0.0, m}}, "coords");
  m = ok;
  m.cells.pop_back();
  rejected({{0.0, m}}, "cells");
  m = ok;
  m.cells[5] = 6;
  rejected({{0.0, ok}, {1.0, m}}, "states[1] cells[5]");
  m = ok;
  m.cells[0] = -1;
  rejected({{0.0, m}}, "cells[0]");
  m = ok;
  m.point_fields[1].values.pop_back();
  rejected({{0.0, m}}, "point_fields[1] ('p') values");
  m = ok;
  m.cell_fields[0].components = 0;
  rejected({{0.0, m}}, "cell_fields[0] ('sigma') components");
  m = ok;
  m.cell_fields[1].name = "a/b";
  rejected({{0.0, m}}, "cell_fields[1] ('a/b') name");
  m = ok;
  m.cell_fields[2].name = "sigma";
  rejected({{0.0, m}}, "cell_fields[2] ('sigma') name is used twice");
}
