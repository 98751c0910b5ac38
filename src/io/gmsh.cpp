#include "cgc/io/gmsh.hpp"

#include <petscdmplex.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "cgc/core/options.hpp"
#include "cgc/core/owned.hpp"
#include "cgc/io/gmsh_file.hpp"
#include "cgc/mesh/faces.hpp"

namespace cgc::io {

namespace {

// ---- mapping strings ----------------------------------------------------------------------

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(s);
  while (std::getline(in, part, sep)) parts.push_back(trimmed(part));
  if (!s.empty() && s.back() == sep) parts.emplace_back();  // getline drops a trailing empty part
  return parts;
}

[[noreturn]] void bad_entry(const char* option, const std::string& entry, const std::string& why) {
  throw std::invalid_argument(std::string(option) + ": entry '" + entry + "' " + why);
}

int positive_int(const std::string& s, const char* option, const std::string& entry) {
  size_t used = 0;
  int v = 0;
  try {
    v = std::stoi(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != s.size() || v < 1) bad_entry(option, entry, "needs positive integers, got '" + s + "'");
  return v;
}

// The spelling of each constraint in -gmsh_bc and in messages.
const std::pair<const char*, mesh::Constraint> constraint_names[] = {{"free", mesh::Constraint::free},
                                                                     {"fixed", mesh::Constraint::fixed},
                                                                     {"driven_plus", mesh::Constraint::driven_plus},
                                                                     {"driven_minus", mesh::Constraint::driven_minus}};

mesh::Constraint constraint_from_name(const std::string& s, const char* option, const std::string& entry) {
  for (const auto& [name, c] : constraint_names)
    if (s == name) return c;
  bad_entry(option, entry, "has '" + s + "', not one of free, fixed, driven_plus, driven_minus");
}

// "G:V,G:V,..." as (G, V text) pairs, every G once.
std::vector<std::pair<int, std::string>> group_entries(const std::string& value, const char* option) {
  std::vector<std::pair<int, std::string>> out;
  if (trimmed(value).empty()) return out;
  for (const std::string& entry : split(value, ',')) {
    const auto colon = entry.find(':');
    if (colon == std::string::npos) bad_entry(option, entry, "is not <group>:<value>");
    const int g = positive_int(trimmed(entry.substr(0, colon)), option, entry);
    for (const auto& e : out)
      if (e.first == g) bad_entry(option, entry, "repeats group " + std::to_string(g));
    out.emplace_back(g, trimmed(entry.substr(colon + 1)));
  }
  return out;
}

std::map<int, int> group_to_body(const std::string& value, const char* option) {
  std::map<int, int> m;
  for (const auto& [g, v] : group_entries(value, option)) m[g] = positive_int(v, option, std::to_string(g) + ":" + v);
  return m;
}

std::map<int, std::array<mesh::Constraint, 3>> group_to_constraints(const std::string& value, const char* option) {
  std::map<int, std::array<mesh::Constraint, 3>> m;
  for (const auto& [g, v] : group_entries(value, option)) {
    const std::string entry = std::to_string(g) + ":" + v;
    const std::vector<std::string> comps = split(v, '/');
    if (comps.size() > 3) bad_entry(option, entry, "has more than 3 components");
    std::array<mesh::Constraint, 3> c{mesh::Constraint::free, mesh::Constraint::free, mesh::Constraint::free};
    for (size_t k = 0; k < comps.size(); ++k) c[k] = constraint_from_name(comps[k], option, entry);
    m[g] = c;
  }
  return m;
}

// ---- reading on rank 0 ----------------------------------------------------------------------

const char* constraint_name(mesh::Constraint c) {
  for (const auto& [name, value] : constraint_names)
    if (value == c) return name;
  return "?";
}

// The file exists and is an ASCII .msh of format 2.2 or 4.1, whole (gmsh_file.hpp); *major is
// 2 or 4.
PetscErrorCode check_header(const std::string& file, int* major) {
  PetscFunctionBeginUser;
  std::ifstream in(file);
  PetscCheck(in.good(), PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot open the file");
  std::string why;
  try {
    *major = checked_gmsh_format(in);
  } catch (const std::runtime_error& e) {
    why = e.what();
  }
  PetscCheck(why.empty(), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s", why.c_str());
  PetscFunctionReturn(0);
}

// PETSc's reader, interpolated, with options of its own: in format 4.1 an element carries all
// physical groups of its entity, and -dm_plex_gmsh_multiple_tags lets every one count, as in
// format 2.2, where Gmsh writes the element once per group.
PetscErrorCode open_gmsh(const std::string& file, DM* dm) {
  int major = 0;
  OwnedOptions opts;  // outlives the viewer that uses it
  OwnedViewer viewer;
  PetscFunctionBeginUser;
  PetscCall(check_header(file, &major));
  PetscCall(PetscOptionsCreate(opts.address()));
  if (major == 4) PetscCall(PetscOptionsSetValue(opts, "-dm_plex_gmsh_multiple_tags", "true"));
  PetscCall(PetscViewerCreate(PETSC_COMM_SELF, viewer.address()));
  PetscCall(PetscObjectSetOptions((PetscObject)viewer.get(), opts));
  PetscCall(PetscViewerSetType(viewer, PETSCVIEWERASCII));
  PetscCall(PetscViewerFileSetMode(viewer, FILE_MODE_READ));
  PetscCall(PetscViewerFileSetName(viewer, file.c_str()));
  PetscCall(DMPlexCreateGmsh(PETSC_COMM_SELF, viewer, PETSC_TRUE, dm));
  PetscCall(viewer.destroy());
  PetscCall(opts.destroy());
  PetscFunctionReturn(0);
}

// One cell type, first order (coordinates on the vertices only).
PetscErrorCode check_cells(DM g, int dim) {
  PetscInt cStart, cEnd, vStart, vEnd, ncoord, other = 0;
  PetscSection cs;
  PetscFunctionBeginUser;
  PetscCheck(dim == 2 || dim == 3, PETSC_COMM_SELF, PETSC_ERR_SUP, "mesh of dimension %d; cgc needs 2 or 3", dim);
  const DMPolytopeType want = dim == 2 ? DM_POLYTOPE_QUADRILATERAL : DM_POLYTOPE_HEXAHEDRON;
  PetscCall(DMPlexGetHeightStratum(g, 0, &cStart, &cEnd));
  PetscCall(DMPlexGetDepthStratum(g, 0, &vStart, &vEnd));
  for (PetscInt c = cStart; c < cEnd; ++c) {
    DMPolytopeType ct;
    PetscCall(DMPlexGetCellType(g, c, &ct));
    other += ct != want;
  }
  PetscCheck(other == 0, PETSC_COMM_SELF, PETSC_ERR_SUP, "%d of its %d cells are not %s (mixed or other cell types); cgc needs %s",
             (int)other, (int)(cEnd - cStart), dim == 2 ? "quadrilaterals" : "hexahedra",
             dim == 2 ? "quadrilaterals in 2D" : "hexahedra in 3D");
  PetscCall(DMGetCoordinateSection(g, &cs));
  PetscCall(PetscSectionGetStorageSize(cs, &ncoord));
  PetscCheck(ncoord == (vEnd - vStart) * dim, PETSC_COMM_SELF, PETSC_ERR_SUP,
             "second-order elements; cgc needs first-order ones (Gmsh: -order 1)");
  PetscFunctionReturn(0);
}

// Mesh nodes: the vertices on cells, in DMPlex order. node_of[v - vStart] = node id or -1.
PetscErrorCode gather_nodes(DM g, mesh::CellMesh* m, std::vector<int>* node_of) {
  PetscInt vStart, vEnd;
  Vec coords;
  PetscSection cs;
  const PetscScalar* X;
  PetscFunctionBeginUser;
  PetscCall(DMPlexGetDepthStratum(g, 0, &vStart, &vEnd));
  PetscCall(DMGetCoordinatesLocal(g, &coords));
  PetscCall(DMGetCoordinateSection(g, &cs));
  PetscCall(VecGetArrayRead(coords, &X));
  node_of->assign(vEnd - vStart, -1);
  for (PetscInt v = vStart; v < vEnd; ++v) {
    PetscInt ns, off;
    PetscCall(DMPlexGetSupportSize(g, v, &ns));
    if (ns == 0) continue;  // a node of a point element only
    PetscCall(PetscSectionGetOffset(cs, v, &off));
    (*node_of)[v - vStart] = m->num_nodes();
    for (int d = 0; d < m->dim; ++d) m->coords.push_back(PetscRealPart(X[off + d]));
  }
  PetscCall(VecRestoreArrayRead(coords, &X));
  PetscFunctionReturn(0);
}

// The node ids of a point's closure vertices, in closure order.
PetscErrorCode closure_nodes(DM g, PetscInt p, const std::vector<int>& node_of, std::vector<int>* nodes) {
  std::vector<PetscInt> vertices;
  PetscFunctionBeginUser;
  PetscCall(mesh::closure_vertices(g, p, &vertices));
  nodes->resize(vertices.size());
  for (size_t i = 0; i < vertices.size(); ++i) (*nodes)[i] = node_of[vertices[i]];
  PetscFunctionReturn(0);
}

std::string at(const mesh::CellMesh& m, const int* nodes, int n) {
  double x[3] = {0, 0, 0};
  for (int k = 0; k < n; ++k)
    for (int d = 0; d < m.dim; ++d) x[d] += m.coords[nodes[k] * m.dim + d] / n;
  std::ostringstream s;
  s << "(" << x[0] << ", " << x[1];
  if (m.dim == 3) s << ", " << x[2];
  s << ")";
  return s.str();
}

// Sign of the cell's measure in kernel order: the quad's area (shoelace); the hexahedron's
// Jacobian at its centre (natural coordinates of node k: the signs in `xi`).
double signed_measure(const mesh::CellMesh& m, const int* n) {
  auto X = [&](int k, int d) { return m.coords[n[k] * m.dim + d]; };
  if (m.dim == 2) {
    double a = 0;
    for (int k = 0; k < 4; ++k) a += X(k, 0) * X((k + 1) % 4, 1) - X((k + 1) % 4, 0) * X(k, 1);
    return a / 2;
  }
  static const int xi[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                               {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
  double J[3][3] = {};
  for (int k = 0; k < 8; ++k)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) J[i][j] += X(k, i) * xi[k][j] / 8;
  return J[0][0] * (J[1][1] * J[2][2] - J[1][2] * J[2][1]) - J[0][1] * (J[1][0] * J[2][2] - J[1][2] * J[2][0]) +
         J[0][2] * (J[1][0] * J[2][1] - J[1][1] * J[2][0]);
}

// Cells in kernel order, positively oriented (a mirror image where the file has them the other
// way round), none twice.
PetscErrorCode gather_cells(DM g, const std::vector<int>& node_of, mesh::CellMesh* m) {
  PetscInt cStart, cEnd;
  std::vector<int> closure;
  std::set<std::vector<int>> seen;
  PetscFunctionBeginUser;
  const int npc = m->nodes_per_cell();
  PetscCall(DMPlexGetHeightStratum(g, 0, &cStart, &cEnd));
  for (PetscInt c = cStart; c < cEnd; ++c) {
    PetscCall(closure_nodes(g, c, node_of, &closure));
    int n[8];
    for (int k = 0; k < npc; ++k) n[k] = closure[mesh::closure_to_kernel(m->dim, k)];
    if (signed_measure(*m, n) < 0) {
      if (m->dim == 2) std::swap(n[1], n[3]);
      else std::swap_ranges(n, n + 4, n + 4);
    }
    std::vector<int> key(n, n + npc);
    std::sort(key.begin(), key.end());
    PetscCheck(seen.insert(key).second, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED,
               "two cells at %s have the same vertices (an element in two physical groups?)", at(*m, n, npc).c_str());
    m->cells.insert(m->cells.end(), n, n + npc);
  }
  PetscFunctionReturn(0);
}

// The values of a label of the serial mesh, ascending (none if the file has no such groups).
PetscErrorCode label_values(DM g, const char* name, std::vector<PetscInt>* values) {
  DMLabel label = nullptr;
  OwnedIS is;
  PetscInt n;
  const PetscInt* v;
  PetscFunctionBeginUser;
  values->clear();
  PetscCall(DMGetLabel(g, name, &label));
  if (!label) PetscFunctionReturn(0);
  PetscCall(DMLabelGetValueIS(label, is.address()));
  PetscCall(ISGetLocalSize(is, &n));
  PetscCall(ISGetIndices(is, &v));
  values->assign(v, v + n);
  std::sort(values->begin(), values->end());  // groups in id order, whatever the file's order
  PetscCall(ISRestoreIndices(is, &v));
  PetscCall(is.destroy());
  PetscFunctionReturn(0);
}

template <class Map>
PetscErrorCode check_present(const Map& map, const std::vector<PetscInt>& values, const char* option, const char* kind) {
  PetscFunctionBeginUser;
  for (const auto& entry : map)
    PetscCheck(std::find(values.begin(), values.end(), entry.first) != values.end(), PETSC_COMM_SELF,
               PETSC_ERR_USER_INPUT, "%s names %s group %d, which the file does not have", option, kind, entry.first);
  PetscFunctionReturn(0);
}

// cell_body from the "Cell Sets" label: every cell in exactly one mapped group.
PetscErrorCode assign_bodies(DM g, const GmshMapping& map, mesh::CellMesh* m) {
  const int nc = static_cast<int>(m->cells.size()) / m->nodes_per_cell();
  std::vector<int> group(nc, 0);
  std::vector<PetscInt> values, cells;
  PetscFunctionBeginUser;
  PetscCall(label_values(g, "Cell Sets", &values));
  PetscCall(check_present(map.body_of_volume_group, values, "-gmsh_bodies", "cell"));
  m->cell_body.assign(nc, 0);
  for (PetscInt v : values) {
    const auto it = map.body_of_volume_group.find((int)v);
    PetscCheck(it != map.body_of_volume_group.end(), PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
               "cell group %d has no body: add it to -gmsh_bodies", (int)v);
    PetscCall(mesh::stratum_points(g, "Cell Sets", v, &cells));
    for (PetscInt c : cells) {
      PetscCheck(group[c] == 0, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "the cell at %s is in cell groups %d and %d",
                 at(*m, &m->cells[c * m->nodes_per_cell()], m->nodes_per_cell()).c_str(), group[c], (int)v);
      group[c] = (int)v;
      m->cell_body[c] = it->second;
    }
  }
  const auto none = std::count(group.begin(), group.end(), 0);
  PetscCheck(none == 0, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "%d of its %d cells are in no physical group, so have no body",
             (int)none, nc);
  PetscFunctionReturn(0);
}

// A boundary face (its nodes in `nodes`) onto the contact surface of `body`, as its cell's
// outward-oriented local face.
PetscErrorCode add_outward_face(DM g, PetscInt face, const std::vector<int>& nodes, int body, mesh::CellMesh* m) {
  PetscInt ns;
  const PetscInt* supp;
  PetscFunctionBeginUser;
  PetscCall(DMPlexGetSupportSize(g, face, &ns));
  PetscCheck(ns == 1, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "the contact face at %s is inside the mesh, not on its boundary",
             at(*m, nodes.data(), m->nodes_per_face()).c_str());
  PetscCall(DMPlexGetSupport(g, face, &supp));
  const int f = mesh::find_face(m->dim, &m->cells[supp[0] * m->nodes_per_cell()], nodes.data());
  PetscCheck(f >= 0, PETSC_COMM_SELF, PETSC_ERR_PLIB, "face not found in its cell");
  mesh::add_contact_face(*m, static_cast<int>(supp[0]), f, body);
  PetscFunctionReturn(0);
}

// Adds a group's constraints to the face's vertices; set_by keeps the group behind each one.
PetscErrorCode constrain(mesh::CellMesh* m, const std::vector<int>& nodes, int group, const std::array<mesh::Constraint, 3>& c,
                         std::vector<std::array<int, 3>>* set_by) {
  PetscFunctionBeginUser;
  for (int n : nodes)
    for (int k = 0; k < m->dim; ++k) {
      if (c[k] == mesh::Constraint::free) continue;
      mesh::Constraint& have = m->constraints[n][k];
      PetscCheck(have == mesh::Constraint::free || have == c[k], PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
                 "component %d of the vertex at %s is %s by group %d and %s by group %d", k, at(*m, &n, 1).c_str(),
                 constraint_name(have), (*set_by)[n][k], constraint_name(c[k]), group);
      have = c[k];
      (*set_by)[n][k] = group;
    }
  PetscFunctionReturn(0);
}

// Contact faces and vertex constraints from the "Face Sets" label; *ignored lists face groups
// that neither option names.
PetscErrorCode gather_faces(DM g, const GmshMapping& map, const std::vector<int>& node_of, mesh::CellMesh* m,
                            std::string* ignored) {
  std::vector<PetscInt> values, faces;
  std::vector<int> nodes;
  std::vector<std::array<int, 3>> set_by(m->num_nodes(), {0, 0, 0});
  PetscFunctionBeginUser;
  PetscCall(label_values(g, "Face Sets", &values));
  PetscCall(check_present(map.contact_of_surface_group, values, "-gmsh_contact", "face"));
  PetscCall(check_present(map.constraint_of_group, values, "-gmsh_bc", "face"));
  for (const auto& [group, c] : map.constraint_of_group)
    PetscCheck(m->dim == 3 || c[2] == mesh::Constraint::free, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
               "-gmsh_bc constrains a third component (group %d) of a 2D mesh", group);
  m->constraints.assign(m->num_nodes(), {mesh::Constraint::free, mesh::Constraint::free, mesh::Constraint::free});
  for (PetscInt v : values) {
    const auto contact = map.contact_of_surface_group.find((int)v);
    const auto bc = map.constraint_of_group.find((int)v);
    if (contact == map.contact_of_surface_group.end() && bc == map.constraint_of_group.end())
      *ignored += (ignored->empty() ? "" : ", ") + std::to_string(v);
    PetscCall(mesh::stratum_points(g, "Face Sets", v, &faces));
    for (PetscInt f : faces) {
      PetscCall(closure_nodes(g, f, node_of, &nodes));
      if (bc != map.constraint_of_group.end()) PetscCall(constrain(m, nodes, (int)v, bc->second, &set_by));
      if (contact != map.contact_of_surface_group.end()) PetscCall(add_outward_face(g, f, nodes, contact->second, m));
    }
  }
  PetscFunctionReturn(0);
}

// The axisymmetric model lives in r = x >= 0 (roundoff below 0 accepted).
PetscErrorCode check_axisymmetric(const mesh::CellMesh& m) {
  PetscFunctionBeginUser;
  if (m.dim != 2) PetscFunctionReturn(0);
  double extent = 0, rmin = 0;
  for (int n = 0; n < m.num_nodes(); ++n) {
    extent = std::max(extent, std::abs(m.coords[2 * n]));
    rmin = std::min(rmin, m.coords[2 * n]);
  }
  PetscCheck(rmin >= -1e-12 * extent, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "a 2D mesh is axisymmetric with x = r >= 0, but a vertex has x = %g", rmin);
  PetscFunctionReturn(0);
}

PetscErrorCode translate(DM g, const GmshMapping& map, mesh::CellMesh* m, std::string* ignored) {
  PetscInt dim;
  std::vector<int> node_of;
  PetscFunctionBeginUser;
  PetscCall(DMGetDimension(g, &dim));
  PetscCall(check_cells(g, (int)dim));
  m->dim = (int)dim;
  PetscCall(gather_nodes(g, m, &node_of));
  PetscCall(check_axisymmetric(*m));
  PetscCall(gather_cells(g, node_of, m));
  PetscCall(assign_bodies(g, map, m));
  PetscCall(gather_faces(g, map, node_of, m, ignored));
  PetscFunctionReturn(0);
}

PetscErrorCode read_and_translate(const std::string& file, const GmshMapping& map, mesh::CellMesh* m, std::string* ignored) {
  OwnedDM g;
  PetscFunctionBeginUser;
  PetscCall(open_gmsh(file, g.address()));
  PetscCall(translate(g, map, m, ignored));
  PetscCall(g.destroy());
  PetscFunctionReturn(0);
}

// Runs f with errors returned, not printed; on failure *message is the first error's message.
template <class F>
PetscErrorCode quietly(F&& f, char (&message)[1024]) {
  PetscFunctionBeginUser;
  PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, nullptr));
  const PetscErrorCode ierr = f();
  PetscCall(PetscPopErrorHandler());
  message[0] = 0;
  if (ierr) {
    char* specific = nullptr;
    PetscCall(PetscErrorMessage(ierr, nullptr, &specific));
    PetscCall(PetscStrncpy(message, specific, sizeof message));
  }
  PetscFunctionReturn(ierr);
}

}  // namespace

GmshMapping parse_gmsh_mapping(const std::string& bodies, const std::string& contact, const std::string& bc) {
  GmshMapping m;
  m.body_of_volume_group = group_to_body(bodies, "-gmsh_bodies");
  m.contact_of_surface_group = group_to_body(contact, "-gmsh_contact");
  m.constraint_of_group = group_to_constraints(bc, "-gmsh_bc");
  return m;
}

PetscErrorCode read_gmsh_options(MPI_Comm comm, GmshOptions* opt) {
  char file[PETSC_MAX_PATH_LEN] = "", bodies[PETSC_MAX_PATH_LEN] = "", contact[PETSC_MAX_PATH_LEN] = "",
       bc[PETSC_MAX_PATH_LEN] = "";
  PetscFunctionBeginUser;
  PetscCall(PetscStrncpy(file, opt->file.c_str(), sizeof file));
  PetscCall(options_block(comm, "Gmsh mesh (include/cgc/io/gmsh.hpp)", [&](PetscOptionItems* PetscOptionsObject) -> PetscErrorCode {
    PetscFunctionBeginUser;
    PetscCall(PetscOptionsString("-gmsh_file", ".msh file, format 2.2 or 4.1, ASCII", "", file, file, sizeof file, nullptr));
    PetscCall(PetscOptionsString("-gmsh_bodies", "cell group:body, ...", "", bodies, bodies, sizeof bodies, nullptr));
    PetscCall(PetscOptionsString("-gmsh_contact", "face group:body of the contact surface, ...", "", contact, contact,
                                 sizeof contact, nullptr));
    PetscCall(PetscOptionsString("-gmsh_bc", "face group:c0/c1[/c2], ... with c in free, fixed, driven_plus, driven_minus",
                                 "", bc, bc, sizeof bc, nullptr));
    PetscFunctionReturn(0);
  }));
  opt->file = file;
  PetscCall(guard(comm, [&] { opt->map = parse_gmsh_mapping(bodies, contact, bc); }));
  PetscFunctionReturn(0);
}

PetscErrorCode read_gmsh_cell_mesh(const std::string& file, const GmshMapping& map, mesh::CellMesh* mesh) {
  std::string ignored;
  char message[1024];
  PetscFunctionBeginUser;
  *mesh = mesh::CellMesh();
  const PetscErrorCode ierr = quietly([&] { return read_and_translate(file, map, mesh, &ignored); }, message);
  PetscCheck(!ierr, PETSC_COMM_SELF, ierr, "Gmsh file '%s': %s", file.c_str(), message);
  if (!ignored.empty())
    PetscCall(PetscPrintf(PETSC_COMM_SELF, "warning: Gmsh file '%s': face groups in neither -gmsh_contact nor -gmsh_bc, ignored: %s\n",
                          file.c_str(), ignored.c_str()));
  PetscFunctionReturn(0);
}

PetscErrorCode create_plex_from_gmsh(MPI_Comm comm, const std::string& file, const GmshMapping& map,
                                     mesh::Partitioner partitioner, DM* dm) {
  PetscMPIInt rank;
  mesh::CellMesh mesh;
  char message[1024] = "";
  int status[2] = {0, 0};  // error code, dimension
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  // A failed read on rank 0 becomes an error on every rank: none waits in a collective call.
  if (rank == 0) {
    status[0] = quietly([&] { return read_gmsh_cell_mesh(file, map, &mesh); }, message);
    status[1] = mesh.dim;
  }
  PetscCallMPI(MPI_Bcast(status, 2, MPI_INT, 0, comm));
  PetscCallMPI(MPI_Bcast(message, sizeof message, MPI_CHAR, 0, comm));
  PetscCheck(status[0] == 0, comm, status[0], "%s", message);
  mesh.dim = status[1];
  PetscCall(mesh::create_plex(comm, mesh, partitioner, dm));
  PetscFunctionReturn(0);
}

}  // namespace cgc::io
