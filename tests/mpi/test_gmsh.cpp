// Gmsh meshes (data/meshes) as distributed DMPlex: the counts of cells, contact faces and
// constrained vertices are those written in the files, at any number of ranks; cells come out
// positively oriented; bad mappings and bad files fail with messages naming the option or file.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cgc/io/gmsh.hpp"

namespace {

using cgc::mesh::Constraint;

// data/meshes/ of the source tree. __FILE__ is relative to the build directory where ccache
// rewrites paths (CCACHE_BASEDIR), and this binary is the build directory's tests/cgc_mpi.
const std::string mesh_dir = [] {
  std::filesystem::path here = __FILE__;
  if (here.is_relative()) here = std::filesystem::canonical("/proc/self/exe").parent_path().parent_path() / here;
  return (here.parent_path().parent_path().parent_path() / "data" / "meshes" / "").lexically_normal().string();
}();

// The mapping written in the comment of two_bodies_2d.msh.
cgc::io::GmshMapping two_bodies_mapping() {
  return cgc::io::parse_gmsh_mapping("1:1,2:2", "11:1,12:2", "21:fixed/fixed,22:free/driven_minus,23:fixed/free");
}

cgc::io::GmshMapping block_mapping() {
  return cgc::io::parse_gmsh_mapping("1:1", "11:1", "21:fixed/fixed/driven_plus, 22:fixed, 23:free/fixed, 24:free/fixed");
}

PetscInt global_sum(PetscInt x) {
  PetscInt s = 0;
  MPI_Allreduce(&x, &s, 1, MPIU_INT, MPI_SUM, PETSC_COMM_WORLD);
  return s;
}

// Points of `label` = `value` that this rank owns, summed over the ranks.
PetscInt owned_in_label(DM dm, const char* label, PetscInt value) {
  std::vector<char> owned;
  cgc::mesh::owned_points(dm, &owned);
  IS is;
  PetscInt n = 0, count = 0;
  const PetscInt* pts;
  DMGetStratumIS(dm, label, value, &is);
  if (is) {
    ISGetLocalSize(is, &n);
    ISGetIndices(is, &pts);
    for (PetscInt i = 0; i < n; ++i) count += owned[pts[i]];
    ISRestoreIndices(is, &pts);
    ISDestroy(&is);
  }
  return global_sum(count);
}

PetscInt owned_vertices(DM dm) {
  std::vector<char> owned;
  cgc::mesh::owned_points(dm, &owned);
  PetscInt vStart, vEnd, count = 0;
  DMPlexGetDepthStratum(dm, 0, &vStart, &vEnd);
  for (PetscInt v = vStart; v < vEnd; ++v) count += owned[v];
  return global_sum(count);
}

PetscInt value_of(DM dm, const char* label, PetscInt p) {
  PetscInt v = -1;
  DMGetLabelValue(dm, label, p, &v);
  return v;
}

// Area (quadrilateral, shoelace) or volume (hexahedron, 2x2x2 Gauss of det J, exact for the
// trilinear map: det J has degree 2 in each natural coordinate) of a cell whose nodes, in kernel
// order, are x[k * dim + d].
double measure(int dim, const double* x) {
  if (dim == 2) {
    double a = 0;
    for (int k = 0; k < 4; ++k) a += x[2 * k] * x[2 * ((k + 1) % 4) + 1] - x[2 * ((k + 1) % 4)] * x[2 * k + 1];
    return a / 2;
  }
  const double g = 1 / std::sqrt(3.0), s[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                                  {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
  double vol = 0;
  for (const auto& q : s) {
    double J[3][3] = {};
    for (int k = 0; k < 8; ++k) {
      const double N[3] = {s[k][0] * (1 + s[k][1] * g * q[1]) * (1 + s[k][2] * g * q[2]) / 8,
                           s[k][1] * (1 + s[k][0] * g * q[0]) * (1 + s[k][2] * g * q[2]) / 8,
                           s[k][2] * (1 + s[k][0] * g * q[0]) * (1 + s[k][1] * g * q[1]) / 8};
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) J[i][j] += x[3 * k + i] * N[j];
    }
    vol += J[0][0] * (J[1][1] * J[2][2] - J[1][2] * J[2][1]) - J[0][1] * (J[1][0] * J[2][2] - J[1][2] * J[2][0]) +
           J[0][2] * (J[1][0] * J[2][1] - J[1][1] * J[2][0]);
  }
  return vol;  // Gauss weights are all 1
}

// Every local cell of `dm` from its closure in kernel order (closure_to_kernel): each a unit
// square or cube in these meshes. Returns the global total measure of body `body`.
double check_cells_and_measure(DM dm, int body) {
  PetscInt dim, cStart, cEnd;
  DM cdm;
  Vec coords;
  PetscSection cs;
  DMGetDimension(dm, &dim);
  DMGetCoordinateDM(dm, &cdm);
  DMGetCoordinatesLocal(dm, &coords);
  DMGetLocalSection(cdm, &cs);
  DMPlexGetHeightStratum(dm, 0, &cStart, &cEnd);
  double total = 0;
  for (PetscInt c = cStart; c < cEnd; ++c) {
    PetscInt n = 0;
    PetscScalar* vals = nullptr;
    DMPlexVecGetClosure(cdm, cs, coords, c, &n, &vals);
    const int npc = dim == 2 ? 4 : 8;
    REQUIRE(n == npc * dim);
    double x[24];
    for (int k = 0; k < npc; ++k)
      for (int d = 0; d < dim; ++d) x[k * dim + d] = PetscRealPart(vals[cgc::mesh::closure_to_kernel(dim, k) * dim + d]);
    DMPlexVecRestoreClosure(cdm, cs, coords, c, &n, &vals);
    const double m = measure(dim, x);
    CAPTURE(c, dim);
    // unit cells; corner coordinates are small integers or halves, exact in binary: roundoff only
    CHECK(m == Approx(1.0).epsilon(1e-14));
    if (value_of(dm, "body", c) == body) total += m;
  }
  double sum = 0;
  MPI_Allreduce(&total, &sum, 1, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
  return sum;
}

// Runs f with PETSc errors returned silently; the message of the first error.
template <class F>
std::string petsc_error(F&& f, PetscErrorCode* code) {
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  *code = f();
  PetscPopErrorHandler();
  char* specific = nullptr;
  PetscErrorMessage(*code, nullptr, &specific);
  return *code && specific ? specific : "";
}

}  // namespace

TEST_CASE("gmsh mapping strings parse and bad entries name their option", "[gmsh]") {
  const cgc::io::GmshMapping m = two_bodies_mapping();
  CHECK(m.body_of_volume_group == std::map<int, int>{{1, 1}, {2, 2}});
  CHECK(m.contact_of_surface_group == std::map<int, int>{{11, 1}, {12, 2}});
  REQUIRE(m.constraint_of_group.size() == 3);
  CHECK(m.constraint_of_group.at(22)[1] == Constraint::driven_minus);
  CHECK(m.constraint_of_group.at(23)[0] == Constraint::fixed);
  CHECK(m.constraint_of_group.at(23)[2] == Constraint::free);  // trailing components are free
  CHECK(cgc::io::parse_gmsh_mapping("", " ", "").body_of_volume_group.empty());

  using Catch::Matchers::Contains;
  CHECK_THROWS_WITH(cgc::io::parse_gmsh_mapping("1-1", "", ""), Contains("-gmsh_bodies") && Contains("'1-1'"));
  CHECK_THROWS_WITH(cgc::io::parse_gmsh_mapping("0:1", "", ""), Contains("-gmsh_bodies"));
  CHECK_THROWS_WITH(cgc::io::parse_gmsh_mapping("1:b", "", ""), Contains("-gmsh_bodies"));
  CHECK_THROWS_WITH(cgc::io::parse_gmsh_mapping("1:1,1:2", "", ""), Contains("-gmsh_bodies") && Contains("repeats group 1"));
  CHECK_THROWS_WITH(cgc::io::parse_gmsh_mapping("1:1,", "", ""), Contains("-gmsh_bodies"));
  CHECK_THROWS_WITH(cgc::io::parse_gmsh_mapping("1:1", "11", ""), Contains("-gmsh_contact") && Contains("'11'"));
  CHECK_THROWS_WITH(cgc::io::parse_gmsh_mapping("1:1", "11:1.5", ""), Contains("-gmsh_contact"));
  CHECK_THROWS_WITH(cgc::io::parse_gmsh_mapping("", "", "21:fixed/fxed"), Contains("-gmsh_bc") && Contains("'fxed'"));
  CHECK_THROWS_WITH(cgc::io::parse_gmsh_mapping("", "", "21:fixed/free/free/free"), Contains("-gmsh_bc"));
  CHECK_THROWS_WITH(cgc::io::parse_gmsh_mapping("", "", "x:fixed"), Contains("-gmsh_bc"));
}

TEST_CASE("gmsh options are read from the PETSc options database", "[gmsh]") {
  PetscOptionsInsertString(nullptr, "-gmsh_file a.msh -gmsh_bodies 1:1,2:2 -gmsh_contact 11:2 -gmsh_bc 21:free/fixed");
  cgc::io::GmshOptions opt;
  REQUIRE(cgc::io::read_gmsh_options(PETSC_COMM_WORLD, &opt) == 0);
  CHECK(opt.file == "a.msh");
  CHECK(opt.map.body_of_volume_group.size() == 2);
  CHECK(opt.map.contact_of_surface_group.at(11) == 2);
  CHECK(opt.map.constraint_of_group.at(21)[1] == Constraint::fixed);
  PetscOptionsInsertString(nullptr, "-gmsh_bc 21:free/welded");
  PetscErrorCode code;
  const std::string msg = petsc_error([&] { return cgc::io::read_gmsh_options(PETSC_COMM_WORLD, &opt); }, &code);
  CHECK(code == PETSC_ERR_USER_INPUT);
  CHECK_THAT(msg, Catch::Matchers::Contains("-gmsh_bc") && Catch::Matchers::Contains("welded"));
  for (const char* name : {"-gmsh_file", "-gmsh_bodies", "-gmsh_contact", "-gmsh_bc"}) PetscOptionsClearValue(nullptr, name);
}

TEST_CASE("gmsh two-body 2D mesh keeps its groups across ranks, formats 2.2 and 4.1", "[gmsh]") {
  const std::string file = GENERATE(std::string("two_bodies_2d.msh"), std::string("two_bodies_2d_v22.msh"));
  const auto part = GENERATE(cgc::mesh::Partitioner::metis, cgc::mesh::Partitioner::ptscotch);
  CAPTURE(file, static_cast<int>(part));
  DM dm;
  REQUIRE(cgc::io::create_plex_from_gmsh(PETSC_COMM_WORLD, mesh_dir + file, two_bodies_mapping(), part, &dm) == 0);
  PetscInt dim, cStart, cEnd;
  DMGetDimension(dm, &dim);
  DMPlexGetHeightStratum(dm, 0, &cStart, &cEnd);
  PetscMPIInt size;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  CHECK(dim == 2);
  if (size > 1) CHECK(cEnd - cStart < 8);  // the 8 cells are shared out, not all on one rank
  // The file: 12 + 6 nodes (the bodies share none), 6 block quads, 2 cap quads.
  CHECK(owned_vertices(dm) == 18);
  CHECK(global_sum(cEnd - cStart) == 8);
  CHECK(owned_in_label(dm, "body", 1) == 6);
  CHECK(owned_in_label(dm, "body", 2) == 2);
  // Curve 11 (block top) 3 edges, curve 12 (cap bottom) 2 edges; curve 31 is not mapped.
  CHECK(owned_in_label(dm, "contact", 1) == 3);
  CHECK(owned_in_label(dm, "contact", 2) == 2);
  // u_r fixed: curve 21 (4 vertices) and the axis 23 (3 block + 2 cap vertices), sharing (0, -2).
  const auto fixed = static_cast<PetscInt>(Constraint::fixed);
  CHECK(owned_in_label(dm, "bc_0", fixed) == 8);
  CHECK(owned_in_label(dm, "bc_0", static_cast<PetscInt>(Constraint::driven_minus)) == 0);
  CHECK(owned_in_label(dm, "bc_1", fixed) == 4);                                             // curve 21
  CHECK(owned_in_label(dm, "bc_1", static_cast<PetscInt>(Constraint::driven_minus)) == 3);   // curve 22
  // The cap is written clockwise in the file: reoriented, all cells have area +1.
  CHECK(check_cells_and_measure(dm, 1) == Approx(6.0).epsilon(1e-14));  // roundoff of 6 unit areas
  CHECK(check_cells_and_measure(dm, 2) == Approx(2.0).epsilon(1e-14));
  DMDestroy(&dm);
}

TEST_CASE("gmsh 2x2x1 hexahedral block keeps its groups across ranks", "[gmsh]") {
  const auto part = GENERATE(cgc::mesh::Partitioner::metis, cgc::mesh::Partitioner::ptscotch);
  DM dm;
  REQUIRE(cgc::io::create_plex_from_gmsh(PETSC_COMM_WORLD, mesh_dir + "block_3d.msh", block_mapping(), part, &dm) == 0);
  PetscInt dim, cStart, cEnd;
  DMGetDimension(dm, &dim);
  DMPlexGetHeightStratum(dm, 0, &cStart, &cEnd);
  CHECK(dim == 3);
  CHECK(owned_vertices(dm) == 18);  // 3 x 3 x 2
  CHECK(global_sum(cEnd - cStart) == 4);
  CHECK(owned_in_label(dm, "body", 1) == 4);
  CHECK(owned_in_label(dm, "contact", 1) == 4);  // the top z = 1
  const auto fixed = static_cast<PetscInt>(Constraint::fixed);
  // bottom z = 0 (9 vertices) fixes x and y and drives z; x = 0 (6) fixes x; y = 0 (6) fixes y;
  // each side plane shares 3 vertices with the bottom.
  CHECK(owned_in_label(dm, "bc_0", fixed) == 12);
  // The entity x = 0 is in groups 22 and 24 (y fixed too): bottom, y = 0 and x = 0 together,
  // 9 + 6 + 6 - 3 - 3 - 2 + 1 (the corner line x = y = 0 has 2 vertices, the origin in all three).
  CHECK(owned_in_label(dm, "bc_1", fixed) == 14);
  CHECK(owned_in_label(dm, "bc_2", static_cast<PetscInt>(Constraint::driven_plus)) == 9);
  CHECK(owned_in_label(dm, "bc_2", fixed) == 0);
  CHECK(check_cells_and_measure(dm, 1) == Approx(4.0).epsilon(1e-14));  // roundoff of 4 unit volumes
  DMDestroy(&dm);
}

TEST_CASE("gmsh cell mesh: contact faces point out, constraints merge where groups meet", "[gmsh]") {
  cgc::mesh::CellMesh m;
  REQUIRE(cgc::io::read_gmsh_cell_mesh(mesh_dir + "two_bodies_2d.msh", two_bodies_mapping(), &m) == 0);
  REQUIRE(m.num_faces() == 5);
  auto X = [&](int n, int d) { return m.coords[n * m.dim + d]; };
  for (int f = 0; f < m.num_faces(); ++f) {
    const int a = m.contact_faces[2 * f], b = m.contact_faces[2 * f + 1];
    // outward normal (t_z, -t_r) of a unit edge: +z on the block top, -z on the cap bottom
    CHECK(X(b, 1) - X(a, 1) == 0.0);
    CHECK(-(X(b, 0) - X(a, 0)) == (m.face_body[f] == 1 ? 1.0 : -1.0));
  }
  auto node_at = [&](double r, double z) {
    for (int n = 0; n < m.num_nodes(); ++n)
      if (X(n, 0) == r && X(n, 1) == z) return n;
    return -1;
  };
  using C = std::array<Constraint, 3>;
  CHECK(m.constraints[node_at(0, -2)] == C{Constraint::fixed, Constraint::fixed, Constraint::free});          // 21 and 23
  CHECK(m.constraints[node_at(0, 1.5)] == C{Constraint::fixed, Constraint::driven_minus, Constraint::free});  // 22 and 23
  CHECK(m.constraints[node_at(3, 0)] == C{Constraint::free, Constraint::free, Constraint::free});             // 31 unmapped

  REQUIRE(cgc::io::read_gmsh_cell_mesh(mesh_dir + "block_3d.msh", block_mapping(), &m) == 0);
  REQUIRE(m.num_faces() == 4);
  for (int f = 0; f < 4; ++f) {
    const int* v = &m.contact_faces[4 * f];
    // a_xi x a_eta ~ (p2 - p0) x (p3 - p1) along +z, the outward normal of the top
    const double ax = X(v[2], 0) - X(v[0], 0), ay = X(v[2], 1) - X(v[0], 1);
    const double bx = X(v[3], 0) - X(v[1], 0), by = X(v[3], 1) - X(v[1], 1);
    CHECK(ax * by - ay * bx == 2.0);  // diagonals of a unit square: |d1 x d2| = 2
  }
}

TEST_CASE("gmsh files that break a rule fail with a message naming the file and the rule", "[gmsh]") {
  using Catch::Matchers::Contains;
  cgc::mesh::CellMesh m;
  PetscErrorCode code;
  auto read = [&](const std::string& file, const cgc::io::GmshMapping& map) {
    return petsc_error([&] { return cgc::io::read_gmsh_cell_mesh(mesh_dir + file, map, &m); }, &code);
  };
  const std::string two = "two_bodies_2d.msh";
  CHECK_THAT(read("mixed_cells_2d.msh", cgc::io::parse_gmsh_mapping("1:1", "", "")),
             Contains("mixed_cells_2d.msh") && Contains("1 of its 2 cells are not quadrilaterals"));
  // the quad is in groups 1 and 2: format 2.2 lists it once per group
  CHECK_THAT(read("duplicate_cell_2d.msh", cgc::io::parse_gmsh_mapping("1:1,2:1", "", "")), Contains("have the same vertices"));
  CHECK_THAT(read("negative_r_2d.msh", cgc::io::parse_gmsh_mapping("1:1", "", "")), Contains("x = -1"));
  CHECK_THAT(read(two, cgc::io::parse_gmsh_mapping("1:1", "", "")), Contains(two) && Contains("cell group 2 has no body"));
  CHECK_THAT(read(two, cgc::io::parse_gmsh_mapping("1:1,2:2,3:3", "", "")), Contains("-gmsh_bodies names cell group 3"));
  CHECK_THAT(read(two, cgc::io::parse_gmsh_mapping("1:1,2:2", "99:1", "")), Contains("-gmsh_contact names face group 99"));
  CHECK_THAT(read(two, cgc::io::parse_gmsh_mapping("1:1,2:2", "", "21:fixed/fixed,23:driven_plus/free")),
             Contains("component 0 of the vertex at (0, -2) is fixed by group 21 and driven_plus by group 23"));
  CHECK_THAT(read(two, cgc::io::parse_gmsh_mapping("1:1,2:2", "", "21:fixed/fixed/fixed")), Contains("third component"));
  CHECK(code == PETSC_ERR_USER_INPUT);
}

TEST_CASE("gmsh: a missing or unreadable file fails on every rank, naming the file", "[gmsh]") {
  using Catch::Matchers::Contains;
  PetscMPIInt rank;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  const std::string garbage = "cgc_test_gmsh_garbage.msh";
  if (rank == 0) {
    FILE* f = std::fopen(garbage.c_str(), "w");
    std::fputs("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\nnot a number\n", f);
    std::fclose(f);
  }
  MPI_Barrier(PETSC_COMM_WORLD);
  for (const std::string& file : {mesh_dir + "no_such_mesh.msh", garbage}) {
    DM dm = nullptr;
    PetscErrorCode code;
    const std::string msg = petsc_error(
        [&] { return cgc::io::create_plex_from_gmsh(PETSC_COMM_WORLD, file, two_bodies_mapping(), cgc::mesh::Partitioner::metis, &dm); },
        &code);
    CAPTURE(file, msg);
    CHECK(code != 0);
    CHECK_THAT(msg, Contains("Gmsh file '" + file + "'"));
    CHECK(dm == nullptr);
  }
  MPI_Barrier(PETSC_COMM_WORLD);
  if (rank == 0) std::remove(garbage.c_str());
}

namespace {
std::string bytes_of(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
}  // namespace

TEST_CASE("gmsh: a truncated or damaged file fails, naming the file, wherever it was cut", "[gmsh]") {
  // Each good file cut at every byte before its last end tag is whole (PETSc's reader alone
  // waits forever at the first cut inside a section), and damaged where a reader could go wrong:
  // an end tag misspelt, node or element counts that are not those listed, a coordinate that is
  // no number, an element on a node that is not there (PETSc's reader reads past its arrays).
  using Catch::Matchers::Contains;
  PetscMPIInt rank;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  const std::string broken = "cgc_test_gmsh_broken_" + std::to_string(rank) + ".msh";
  auto refused = [&](const std::string& text, const cgc::io::GmshMapping& map) {
    std::ofstream(broken, std::ios::binary) << text;
    cgc::mesh::CellMesh m;
    PetscErrorCode code;
    const std::string msg = petsc_error([&] { return cgc::io::read_gmsh_cell_mesh(broken, map, &m); }, &code);
    return code != 0 && msg.find("Gmsh file '" + broken + "'") != std::string::npos;
  };
  const std::vector<std::pair<std::string, cgc::io::GmshMapping>> good = {
      {"two_bodies_2d.msh", two_bodies_mapping()}, {"two_bodies_2d_v22.msh", two_bodies_mapping()}, {"block_3d.msh", block_mapping()}};
  for (const auto& [name, map] : good) {
    const std::string text = bytes_of(mesh_dir + name);
    REQUIRE(!refused(text, map));  // (whole, it reads)
    const size_t end = text.rfind("$EndElements");
    for (size_t cut = 0; cut <= end + 11; cut += 1 + rank) {  // (ranks share the cuts out)
      CAPTURE(name, cut, text.substr(cut > 20 ? cut - 20 : 0, 20));
      CHECK(refused(text.substr(0, cut), map));
    }
  }
  const std::string v22 = bytes_of(mesh_dir + "two_bodies_2d_v22.msh"), v41 = bytes_of(mesh_dir + "two_bodies_2d.msh");
  auto damaged = [&](std::string t, const std::string& from, const std::string& to) {
    const size_t at = t.find(from);
    REQUIRE(at != std::string::npos);
    return t.replace(at, from.size(), to);
  };
  for (const std::string& text :
       {damaged(v22, "$EndNodes", "$EndNode"), damaged(v22, "$Nodes\n18", "$Nodes\n19"), damaged(v22, "$Nodes\n18", "$Nodes\n-3"),
        damaged(v22, "\n1 0 -2 0\n", "\n1 0 -2 zero\n"), damaged(v22, "\n1 1 2 21 1 1 2\n", "\n1 1 2 21 1 1 99\n"),
        damaged(v22, "\n1 1 2 21 1 1 2\n", "\n1 77 2 21 1 1 2\n"), damaged(v22, "$Elements\n23", "$Elements\n24"),
        damaged(v22, "$EndElements", "$EndElement"), damaged(v41, "\n4 4 8\n", "\n4 4 80\n"), damaged(v41, "\n4 4 8\n", "\n4 4\n"),
        damaged(v41, "$Nodes\n2 18 1 18", "$Nodes\n2 17 1 18"), damaged(v41, "$Entities", "$Entitie")}) {
    CAPTURE(text);
    CHECK(refused(text, two_bodies_mapping()));
  }
  std::remove(broken.c_str());
}
