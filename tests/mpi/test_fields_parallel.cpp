// The fields written collectively, each rank from its own piece: the same files as the whole mesh
// written from one process, for a hand-made partition (bit for bit) and for a state of the
// two-body sphere scene sampled on 2 ranks against the same state sampled on 1 (the partition
// renumbers the nodes and cells: compared as sets keyed by the reference positions).
#include <catch2/catch.hpp>

#include <petscsys.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "cgc/assembly/field_sampler.hpp"
#include "cgc/assembly/problem.hpp"
#include "cgc/core/options.hpp"
#include "cgc/io/fields.hpp"
#include "cgc/scene/sphere_scene.hpp"

namespace {

namespace fs = std::filesystem;
using States = std::vector<std::pair<double, cgc::mesh::FieldMesh>>;

// A directory every rank agrees on (rank 0 makes it), removed at the end.
class SharedDir {
public:
  SharedDir() {
    PetscMPIInt rank;
    MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
    char name[256] = {0};
    if (rank == 0) {
      std::string pattern = (fs::temp_directory_path() / "cgc_pfields_XXXXXX").string();
      if (mkdtemp(pattern.data())) std::snprintf(name, sizeof name, "%s", pattern.c_str());
    }
    MPI_Bcast(name, sizeof name, MPI_CHAR, 0, PETSC_COMM_WORLD);
    path_ = name;
  }
  ~SharedDir() {
    MPI_Barrier(PETSC_COMM_WORLD);
    PetscMPIInt rank;
    MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
    std::error_code ec;
    if (rank == 0) fs::remove_all(path_, ec);
  }
  SharedDir(const SharedDir&) = delete;
  SharedDir& operator=(const SharedDir&) = delete;
  bool ok() const { return !path_.empty(); }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

private:
  fs::path path_;
};

// An n x 2 strip of quads with fields that are functions of the global ids; `first, count`: the
// cells of the piece, whose nodes are the columns it owns (columns [first, first + count), the
// last piece the closing column too). first = 0, count = n: the whole strip.
cgc::mesh::FieldMesh strip(int n, int first, int count) {
  cgc::mesh::FieldMesh m;
  m.dim = 2;
  const int last_column = first + count + (first + count == n ? 1 : 0);
  for (int c = first; c < last_column; ++c)
    for (int r = 0; r < 2; ++r) m.coords.insert(m.coords.end(), {c + 0.01 * std::sqrt(c + 2.0), r + 0.0});
  cgc::mesh::Field d{"displacement", 2, {}}, s{"sigma_z", 1, {}};
  for (int c = first; c < last_column; ++c)
    for (int r = 0; r < 2; ++r) d.values.insert(d.values.end(), {std::sqrt(2 * c + r + 3.0), -std::sqrt(c + 7.0 * r)});
  for (int e = first; e < first + count; ++e) {
    m.cells.insert(m.cells.end(), {2 * e, 2 * e + 2, 2 * e + 3, 2 * e + 1});
    s.values.push_back(std::sqrt(e + 11.0));
  }
  m.point_fields = {d};
  m.cell_fields = {s};
  return m;
}

void require_same_dataset(const std::string& a, const std::string& b, const std::string& set) {
  const cgc::io::H5Array x = cgc::io::read_h5_dataset(a, set), y = cgc::io::read_h5_dataset(b, set);
  CAPTURE(set);
  CHECK(x.shape == y.shape);
  CHECK(x.values == y.values);
}

// Per node: reference position (current - displacement), displacement, traction; per cell: the
// sorted reference positions of its nodes, then its fields. Sorted, so partitions compare.
struct Keyed {
  std::vector<std::vector<double>> nodes, cells;
};

Keyed keyed(const std::string& h5, int dim) {
  const auto X = cgc::io::read_h5_dataset(h5, "/state_0/geometry"), T = cgc::io::read_h5_dataset(h5, "/state_0/topology");
  const auto D = cgc::io::read_h5_dataset(h5, "/state_0/point/displacement");
  const auto C = cgc::io::read_h5_dataset(h5, "/state_0/point/contact_traction");
  const auto S = cgc::io::read_h5_dataset(h5, "/state_0/cell/cauchy_stress");
  const auto B = cgc::io::read_h5_dataset(h5, "/state_0/cell/body");
  Keyed k;
  const size_t n = X.shape[0], npc = T.shape[1];
  std::vector<std::vector<double>> reference(n);
  for (size_t i = 0; i < n; ++i) {
    for (int c = 0; c < dim; ++c) reference[i].push_back(X.values[3 * i + c] - D.values[3 * i + c]);
    std::vector<double> row = reference[i];
    for (int c = 0; c < dim; ++c) row.push_back(D.values[3 * i + c]);
    for (int c = 0; c < dim; ++c) row.push_back(C.values[3 * i + c]);
    k.nodes.push_back(row);
  }
  for (size_t e = 0; e < T.shape[0]; ++e) {
    std::vector<std::vector<double>> corners;
    for (size_t j = 0; j < npc; ++j) corners.push_back(reference[static_cast<size_t>(T.values[e * npc + j])]);
    std::sort(corners.begin(), corners.end());
    std::vector<double> row;
    for (const auto& c : corners) row.insert(row.end(), c.begin(), c.end());
    row.insert(row.end(), S.values.begin() + 9 * e, S.values.begin() + 9 * e + 9);
    row.push_back(B.values[e]);
    k.cells.push_back(row);
  }
  std::sort(k.nodes.begin(), k.nodes.end());
  std::sort(k.cells.begin(), k.cells.end());
  return k;
}

// The sphere on the rigid flat at u = -0.8 r0 (the pole 0.8 r0 from the flat, in the law's
// tensile range) with a smooth field on the rigid guess.
PetscErrorCode sample(MPI_Comm comm, const std::string& path) {
  cgc::scene::SphereSceneOptions o;
  o.rigid_flat = true;  // one body: the partition's cut runs through the contact surface
  o.mesh.h = 1.0;
  o.mesh.fine_extent = 0.3;
  o.mesh.growth = 1.4;
  o.quadrature = 4;
  o.cutoff = 6.0;
  o.mesh.R = o.R();
  o.validate();
  std::unique_ptr<cgc::assembly::Problem> p;
  const double u = -0.8;
  Vec x;
  PetscScalar* a;
  cgc::mesh::FieldMesh piece;
  PetscFunctionBeginUser;
  PetscCall(cgc::scene::make_sphere_problem(comm, o, &p));
  PetscCall(VecDuplicate(p->template_vector(), &x));
  PetscCall(p->initial_guess(u, x));
  const std::vector<double> key = p->dof_positions();  // (X, Y, Z, component) per local dof
  PetscCall(VecGetArray(x, &a));
  for (size_t i = 0; 4 * i < key.size(); ++i) a[i] += 0.3 * std::sin(0.09 * key[4 * i] + 0.05 * key[4 * i + 2] + key[4 * i + 3]);
  PetscCall(VecRestoreArray(x, &a));
  PetscCall(cgc::assembly::field_mesh(*p, x, u, &piece));
  PetscCall(VecDestroy(&x));
  PetscCall(cgc::guard(comm, [&] { cgc::io::write_xdmf(comm, path, {{0.0, piece}}); }));
  PetscFunctionReturn(0);
}

}  // namespace

TEST_CASE("fields: pieces written collectively make the whole mesh's file, bit for bit") {
  PetscMPIInt rank, size;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  SharedDir dir;
  REQUIRE(dir.ok());
  const int n = 7, per = n / size, first = rank * per, count = rank == size - 1 ? n - first : per;
  States pieces{{0.5, strip(n, first, count)}, {1.5, strip(n, first, count)}};
  cgc::io::write_xdmf(PETSC_COMM_WORLD, dir.file("pieces"), pieces);
  if (rank == 0) cgc::io::write_xdmf(dir.file("whole"), {{0.5, strip(n, 0, n)}, {1.5, strip(n, 0, n)}});
  MPI_Barrier(PETSC_COMM_WORLD);
  if (rank == 0) {
    for (const char* set : {"/state_0/geometry", "/state_0/topology", "/state_0/point/displacement",
                            "/state_1/cell/sigma_z", "/state_1/geometry"})
      require_same_dataset(dir.file("pieces.h5"), dir.file("whole.h5"), set);
    // The index differs in nothing but the file it names.
    auto text = [](const std::string& f) {
      std::ifstream in(f);
      return std::string(std::istreambuf_iterator<char>(in), {});
    };
    std::string pieces_xmf = text(dir.file("pieces.xmf")), whole_xmf = text(dir.file("whole.xmf"));
    for (size_t at; (at = pieces_xmf.find("pieces.h5")) != std::string::npos;) pieces_xmf.replace(at, 9, "whole.h5");
    CHECK(pieces_xmf == whole_xmf);
  }
}

TEST_CASE("fields: a piece inconsistent on one rank is refused on every rank") {
  PetscMPIInt rank, size;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  SharedDir dir;
  REQUIRE(dir.ok());
  States pieces{{0.5, strip(4, 0, 4)}};
  if (rank == size - 1) pieces[0].second.cell_fields[0].values.pop_back();
  CHECK_THROWS_AS(cgc::io::write_xdmf(PETSC_COMM_WORLD, dir.file("bad"), pieces), std::invalid_argument);
  if (rank == 0) CHECK_FALSE(fs::exists(dir.file("bad.h5")));
}

TEST_CASE("fields: the sphere scene's state sampled on 2 ranks is the one sampled on 1") {
  PetscMPIInt rank, size;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  if (size == 1) return;  // run under mpirun -n 2: rank 0 alone is the 1-rank reference
  SharedDir dir;
  REQUIRE(dir.ok());
  REQUIRE(sample(PETSC_COMM_WORLD, dir.file("two")) == 0);
  if (rank == 0) REQUIRE(sample(PETSC_COMM_SELF, dir.file("one")) == 0);
  MPI_Barrier(PETSC_COMM_WORLD);
  if (rank != 0) return;
  const Keyed two = keyed(dir.file("two.h5"), 2), one = keyed(dir.file("one.h5"), 2);
  REQUIRE(two.nodes.size() == one.nodes.size());
  REQUIRE(two.cells.size() == one.cells.size());
  // Positions and displacements are the same numbers (the field is a function of the reference
  // position); tractions and stresses are sums whose order the partition changes: roundoff of
  // the largest entry.
  double tmax = 0, smax = 0;
  for (const auto& r : one.nodes) tmax = std::max({tmax, std::abs(r[4]), std::abs(r[5])});
  for (const auto& r : one.cells)
    for (size_t c = 8; c < 17; ++c) smax = std::max(smax, std::abs(r[c]));
  REQUIRE(tmax > 0);
  for (size_t i = 0; i < one.nodes.size(); ++i)
    for (size_t c = 0; c < one.nodes[i].size(); ++c) {
      CAPTURE(i, c);
      CHECK(std::abs(two.nodes[i][c] - one.nodes[i][c]) <= (c < 4 ? 0.0 : 1e-12 * tmax + 1e-9 * std::abs(one.nodes[i][c])));
    }
  for (size_t e = 0; e < one.cells.size(); ++e)
    for (size_t c = 0; c < one.cells[e].size(); ++c) {
      CAPTURE(e, c);
      CHECK(std::abs(two.cells[e][c] - one.cells[e][c]) <= (c < 8 ? 0.0 : 1e-12 * smax));
    }
}
