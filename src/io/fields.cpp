#include "cgc/io/fields.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>

#include "cgc/core/replace_file.hpp"
#include "fields_detail.hpp"

namespace cgc::io {

using namespace detail;

namespace {

// ---------------------------------------------------------------------------------------------
// HDF5 access: every call checked, failures become std::runtime_error naming the file.

// HDF5 prints its error stack to stderr by default; while a file is open here the deepest
// message goes into the exception instead. The previous handler is restored afterwards.
class QuietErrors {
public:
  QuietErrors() : saved_(H5Eget_auto2(H5E_DEFAULT, &func_, &data_) >= 0) {
    if (saved_ && H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr) < 0) saved_ = false;
  }
  ~QuietErrors() {
    if (saved_) H5Eset_auto2(H5E_DEFAULT, func_, data_);
  }
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;

private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
  bool saved_;
};

herr_t keep_deepest(unsigned, const H5E_error2_t* err, void* out) {
  if (err && err->desc) *static_cast<std::string*>(out) = std::string(err->func_name) + ": " + err->desc;
  return 0;
}

// The innermost entry of HDF5's error stack (e.g. the errno text of a failed open).
std::string hdf5_detail() {
  std::string detail;
  if (H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, keep_deepest, &detail) < 0) detail.clear();
  if (H5Eclear2(H5E_DEFAULT) < 0 && detail.empty()) detail = "HDF5 error stack unreadable";
  return detail.empty() ? "no HDF5 error detail" : detail;
}

// An HDF5 identifier with its close function; close() reports the status, the destructor (error
// paths only) cannot.
class Handle {
public:
  using Close = herr_t (*)(hid_t);
  Handle(hid_t id, Close close) : id_(id), close_(close) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  herr_t close() {
    const herr_t status = close_(id_);
    id_ = -1;
    return status;
  }

private:
  hid_t id_;
  Close close_;
};

// The rows [first, first + count) of a dataset's first dimension.
struct Rows {
  hsize_t first = 0, count = 0;
};

class H5File {
public:
  enum class Mode { create, read };
  // comm != MPI_COMM_NULL: created collectively with the MPI-IO driver, every write collective.
  H5File(const std::string& path, Mode mode, MPI_Comm comm = MPI_COMM_NULL)
      : path_(path), access_(file_access(comm), H5Pclose), transfer_(transfer(comm), H5Pclose),
        file_(mode == Mode::create ? H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access_.get())
                                   : H5Fopen(path.c_str(), H5F_ACC_RDONLY, access_.get()),
              H5Fclose) {
    if (access_.get() < 0 || transfer_.get() < 0) fail("cannot set up the MPI-IO driver for");
    if (file_.get() < 0) fail(mode == Mode::create ? "cannot create" : "cannot open");
  }

  void group(const std::string& name) const {
    Handle g(H5Gcreate2(file_.get(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    if (g.get() < 0) fail("cannot create group " + name + " in");
    check(g.close(), "cannot close group " + name + " in");
  }

  // The dataset `name` of the whole `shape`, of which this process writes `rows` from `data`.
  void write(const std::string& name, const std::vector<hsize_t>& shape, Rows rows, hid_t file_type, hid_t mem_type,
             const void* data) const {
    Handle space(H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr), H5Sclose);
    if (space.get() < 0) fail("cannot make the dataspace of " + name + " in");
    Handle set(H5Dcreate2(file_.get(), name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT,
                          H5P_DEFAULT),
               H5Dclose);
    if (set.get() < 0) fail("cannot create dataset " + name + " in");
    std::vector<hsize_t> start(shape.size(), 0), count = shape;
    start[0] = rows.first;
    count[0] = std::max<hsize_t>(rows.count, 1);  // (an empty piece selects nothing of one row)
    Handle memory(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), H5Sclose);
    if (memory.get() < 0) fail("cannot make the memory dataspace of " + name + " for");
    if (rows.count == 0) {
      check(H5Sselect_none(space.get()), "cannot select in " + name + " of");
      check(H5Sselect_none(memory.get()), "cannot select in the memory of " + name + " for");
    } else {
      check(H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr),
            "cannot select rows of " + name + " in");
    }
    check(H5Dwrite(set.get(), mem_type, memory.get(), space.get(), transfer_.get(), data), "cannot write " + name + " in");
    check(set.close(), "cannot close " + name + " in");
    check(memory.close(), "cannot close the memory dataspace of " + name + " for");
    check(space.close(), "cannot close the dataspace of " + name + " in");
  }

  void attribute(const std::string& object, const std::string& name, hid_t file_type, hid_t mem_type,
                 const void* value) const {
    const std::string what = "attribute " + name + " of " + object;
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    if (space.get() < 0) fail("cannot make the dataspace of " + what + " in");
    Handle attr(H5Acreate_by_name(file_.get(), object.c_str(), name.c_str(), file_type, space.get(),
                                  H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                H5Aclose);
    if (attr.get() < 0) fail("cannot create " + what + " in");
    check(H5Awrite(attr.get(), mem_type, value), "cannot write " + what + " in");
    check(attr.close(), "cannot close " + what + " in");
    check(space.close(), "cannot close the dataspace of " + what + " in");
  }

  H5Array read(const std::string& name) const {
    Handle set(H5Dopen2(file_.get(), name.c_str(), H5P_DEFAULT), H5Dclose);
    if (set.get() < 0) fail("cannot open dataset " + name + " in");
    Handle space(H5Dget_space(set.get()), H5Sclose);
    if (space.get() < 0) fail("cannot get the dataspace of " + name + " in");
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (rank < 0) fail("cannot get the rank of " + name + " in");
    std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
    if (H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr) < 0)
      fail("cannot get the shape of " + name + " in");
    H5Array out{std::vector<std::size_t>(dims.begin(), dims.end()), {}};
    std::size_t count = 1;
    for (std::size_t d : out.shape) count *= d;
    out.values.resize(count);
    if (count > 0)
      check(H5Dread(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.values.data()),
            "cannot read " + name + " as double from");
    check(space.close(), "cannot close the dataspace of " + name + " in");
    check(set.close(), "cannot close " + name + " in");
    return out;
  }

  std::vector<double> read_attribute(const std::string& object, const std::string& name) const {
    const std::string what = "attribute " + name + " of " + object;
    Handle attr(H5Aopen_by_name(file_.get(), object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
                H5Aclose);
    if (attr.get() < 0) fail("cannot open " + what + " in");
    Handle space(H5Aget_space(attr.get()), H5Sclose);
    if (space.get() < 0) fail("cannot get the dataspace of " + what + " in");
    const hssize_t count = H5Sget_simple_extent_npoints(space.get());
    if (count < 0) fail("cannot get the size of " + what + " in");
    std::vector<double> out(static_cast<std::size_t>(count));
    if (count > 0) check(H5Aread(attr.get(), H5T_NATIVE_DOUBLE, out.data()), "cannot read " + what + " from");
    check(space.close(), "cannot close the dataspace of " + what + " in");
    check(attr.close(), "cannot close " + what + " in");
    return out;
  }

  // Closing flushes the data: a failure here means the file is incomplete.
  void close() { check(file_.close(), "cannot close"); }

private:
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("HDF5: " + what + " " + path_ + " (" + hdf5_detail() + ")");
  }
  void check(herr_t status, const std::string& what) const {
    if (status < 0) fail(what);
  }

  static hid_t file_access(MPI_Comm comm) {
    if (comm == MPI_COMM_NULL) return H5Pcopy(H5P_FILE_ACCESS_DEFAULT);
    const hid_t plist = H5Pcreate(H5P_FILE_ACCESS);
    if (plist >= 0 && H5Pset_fapl_mpio(plist, comm, MPI_INFO_NULL) < 0) {
      H5Pclose(plist);
      return -1;
    }
    return plist;
  }
  static hid_t transfer(MPI_Comm comm) {
    const hid_t plist = H5Pcreate(H5P_DATASET_XFER);
    if (plist >= 0 && comm != MPI_COMM_NULL && H5Pset_dxpl_mpio(plist, H5FD_MPIO_COLLECTIVE) < 0) {
      H5Pclose(plist);
      return -1;
    }
    return plist;
  }

  QuietErrors quiet_;  // declared first: restored after the file is closed
  std::string path_;
  Handle access_, transfer_;
  Handle file_;
};

// ---------------------------------------------------------------------------------------------
// Input checks, all before any file is touched.

int nodes_per_cell(int dim) { return dim == 2 ? 4 : 8; }

bool valid_name(const std::string& name) {
  auto letter = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; };
  auto digit = [](char c) { return c >= '0' && c <= '9'; };
  if (name.empty() || !letter(name[0])) return false;
  for (char c : name)
    if (!letter(c) && !digit(c) && c != '.' && c != '-') return false;
  return true;
}

void check_fields(const std::vector<mesh::Field>& fields, std::size_t count, const std::string& where) {
  std::set<std::string> names;
  for (std::size_t k = 0; k < fields.size(); ++k) {
    const mesh::Field& f = fields[k];
    const std::string at = where + "[" + std::to_string(k) + "] ('" + f.name + "')";
    if (!valid_name(f.name)) invalid(at, "name must match [A-Za-z_][A-Za-z0-9_.-]*");
    if (!names.insert(f.name).second) invalid(at, "name is used twice");
    if (f.components < 1) invalid(at, "components must be >= 1, got " + std::to_string(f.components));
    if (f.values.size() != count * static_cast<std::size_t>(f.components))
      invalid(at, "values must hold components * " + std::to_string(count) + " = " +
                      std::to_string(count * static_cast<std::size_t>(f.components)) + " numbers, got " +
                      std::to_string(f.values.size()));
  }
}


// A piece whose cells name nodes of [0, nodes); a whole mesh has at least one node and one cell.
void check_mesh(const mesh::FieldMesh& m, const std::string& where, bool whole, std::size_t nodes) {
  if (m.dim != 2 && m.dim != 3) invalid(where, "dim must be 2 or 3, got " + std::to_string(m.dim));
  if ((whole && m.coords.empty()) || m.coords.size() % static_cast<std::size_t>(m.dim) != 0)
    invalid(where, std::string("coords must hold dim values per node") + (whole ? ", at least one node" : "") +
                       ", got " + std::to_string(m.coords.size()) + " values");
  const std::size_t npe = static_cast<std::size_t>(nodes_per_cell(m.dim));
  if ((whole && m.cells.empty()) || m.cells.size() % npe != 0)
    invalid(where, "cells must hold " + std::to_string(npe) + " node ids per cell" + (whole ? ", at least one cell" : "") +
                       ", got " + std::to_string(m.cells.size()) + " ids");
  for (std::size_t k = 0; k < m.cells.size(); ++k)
    if (m.cells[k] < 0 || static_cast<std::size_t>(m.cells[k]) >= nodes)
      invalid(where, "cells[" + std::to_string(k) + "] must be in [0, " + std::to_string(nodes) + "), got " +
                         std::to_string(m.cells[k]));
  check_fields(m.point_fields, node_count(m), where + ".point_fields");
  check_fields(m.cell_fields, cell_count(m), where + ".cell_fields");
}

// ---------------------------------------------------------------------------------------------
// Stored layout, shared by the HDF5 and the XDMF writer.

int stored_components(int components) { return components == 2 ? 3 : components; }

std::vector<hsize_t> stored_shape(std::size_t count, int components) {
  if (components == 1) return {count};
  return {count, static_cast<hsize_t>(stored_components(components))};
}

// Entity-major values with `from` components widened to `to` by zeros.
std::vector<double> padded(const std::vector<double>& values, int from, int to) {
  const std::size_t f = static_cast<std::size_t>(from), t = static_cast<std::size_t>(to);
  const std::size_t count = values.size() / f;
  std::vector<double> out(count * t, 0.0);
  for (std::size_t e = 0; e < count; ++e)
    for (std::size_t c = 0; c < f; ++c) out[e * t + c] = values[e * f + c];
  return out;
}

std::string state_group(std::size_t i) { return "/state_" + std::to_string(i); }

void write_fields(const H5File& h5, const std::string& group, const std::vector<mesh::Field>& fields, hsize_t total,
                  Rows rows) {
  for (const mesh::Field& f : fields) {
    const std::vector<double> values = padded(f.values, f.components, stored_components(f.components));
    h5.write(group + "/" + f.name, stored_shape(total, f.components), rows, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
             values.data());
  }
}

void write_state(const H5File& h5, std::size_t i, double value, const mesh::FieldMesh& m, const Extent& e) {
  const std::string g = state_group(i);
  const Rows nodes{e.first_node, node_count(m)}, cells{e.first_cell, cell_count(m)};
  h5.group(g);
  h5.group(g + "/point");
  h5.group(g + "/cell");
  h5.attribute(g, "time", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value);
  h5.attribute(g, "dim", H5T_STD_I32LE, H5T_NATIVE_INT, &m.dim);
  const std::vector<double> xyz = padded(m.coords, m.dim, 3);
  h5.write(g + "/geometry", {e.nodes, 3}, nodes, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, xyz.data());
  h5.write(g + "/topology", {e.cells, static_cast<hsize_t>(nodes_per_cell(m.dim))}, cells, H5T_STD_I32LE,
           H5T_NATIVE_INT, m.cells.data());
  write_fields(h5, g + "/point", m.point_fields, e.nodes, nodes);
  write_fields(h5, g + "/cell", m.cell_fields, e.cells, cells);
}

// ---------------------------------------------------------------------------------------------
// XDMF 3 text.

std::string xml_escaped(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '&') out += "&amp;";
    else if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

std::string exact(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

std::string data_item(const std::string& h5name, const std::string& dataset, const std::vector<hsize_t>& shape,
                      bool integer) {
  std::string dims;
  for (hsize_t d : shape) dims += (dims.empty() ? "" : " ") + std::to_string(d);
  return "<DataItem Dimensions=\"" + dims + "\" NumberType=\"" + (integer ? "Int" : "Float") +
         "\" Precision=\"" + (integer ? "4" : "8") + "\" Format=\"HDF\">" + xml_escaped(h5name) + ":" +
         dataset + "</DataItem>";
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

void xmf_fields(std::ostream& out, const std::string& h5name, const std::string& group,
                const std::vector<mesh::Field>& fields, hsize_t count, const char* center) {
  for (const mesh::Field& f : fields)
    out << "        <Attribute Name=\"" << f.name << "\" AttributeType=\"" << attribute_type(f.components)
        << "\" Center=\"" << center << "\">\n          "
        << data_item(h5name, group + "/" + f.name, stored_shape(count, f.components), false)
        << "\n        </Attribute>\n";
}

void xmf_state(std::ostream& out, const std::string& h5name, std::size_t i, double value, const mesh::FieldMesh& m,
               const Extent& e) {
  const std::string g = state_group(i);
  const hsize_t nc = e.cells;
  out << "      <Grid Name=\"state_" << i << "\" GridType=\"Uniform\">\n"
      << "        <Time Value=\"" << exact(value) << "\"/>\n"
      << "        <Topology TopologyType=\"" << (m.dim == 2 ? "Quadrilateral" : "Hexahedron")
      << "\" NumberOfElements=\"" << nc << "\">\n          "
      << data_item(h5name, g + "/topology", {nc, static_cast<hsize_t>(nodes_per_cell(m.dim))}, true)
      << "\n        </Topology>\n"
      << "        <Geometry GeometryType=\"XYZ\">\n          "
      << data_item(h5name, g + "/geometry", {e.nodes, 3}, false) << "\n        </Geometry>\n";
  xmf_fields(out, h5name, g + "/point", m.point_fields, e.nodes, "Node");
  xmf_fields(out, h5name, g + "/cell", m.cell_fields, nc, "Cell");
  out << "      </Grid>\n";
}

void write_xmf(const std::string& path, const std::string& h5name,
               const std::vector<std::pair<double, mesh::FieldMesh>>& states, const std::vector<Extent>& extents) {
  std::ostringstream text;
  text << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n"
       << "    <Grid Name=\"states\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t i = 0; i < states.size(); ++i)
    xmf_state(text, h5name, i, states[i].first, states[i].second, extents[i]);
  text << "    </Grid>\n  </Domain>\n</Xdmf>\n";
  if (!replace_file(path, text.str())) throw std::runtime_error("XDMF: cannot write " + path + ": " + std::strerror(errno));
}

// The HDF5 file, written beside and renamed into place by `root` (as the index after it): never
// half written.
void write_h5(const std::string& h5path, const std::vector<std::pair<double, mesh::FieldMesh>>& states,
              const std::vector<Extent>& extents, MPI_Comm comm, bool root) {
  H5File h5(replacement_of(h5path), H5File::Mode::create, comm);
  for (std::size_t i = 0; i < states.size(); ++i) write_state(h5, i, states[i].first, states[i].second, extents[i]);
  h5.close();
  if (root && !finish_replacing(h5path)) throw std::runtime_error("HDF5: cannot write " + h5path + ": " + std::strerror(errno));
}

}  // namespace

namespace detail {

[[noreturn]] void invalid(const std::string& where, const std::string& what) {
  throw std::invalid_argument("write_xdmf: " + where + " " + what);
}

std::size_t node_count(const mesh::FieldMesh& m) { return m.coords.size() / static_cast<std::size_t>(m.dim); }
std::size_t cell_count(const mesh::FieldMesh& m) { return m.cells.size() / static_cast<std::size_t>(nodes_per_cell(m.dim)); }

// `nodes`: the whole mesh's node count of each state (a whole mesh: its own).
void check_states(const std::vector<std::pair<double, mesh::FieldMesh>>& states, bool whole,
                  const std::vector<std::size_t>& nodes) {
  if (states.empty()) invalid("states", "must hold at least one state");
  for (std::size_t i = 0; i < states.size(); ++i) {
    const std::string where = "states[" + std::to_string(i) + "]";
    const double value = states[i].first;
    if (!std::isfinite(value)) invalid(where, "value must be finite");
    if (i > 0 && !(value > states[i - 1].first))
      invalid(where, "value must exceed the previous state's (ParaView orders grids by time)");
    check_mesh(states[i].second, where, whole, nodes[i]);
  }
}

void write_files(const std::string& path_without_extension, const std::vector<std::pair<double, mesh::FieldMesh>>& states,
                 const std::vector<Extent>& extents, MPI_Comm comm, bool root) {
  const std::string h5path = path_without_extension + ".h5";
  write_h5(h5path, states, extents, comm, root);
  if (root)
    write_xmf(path_without_extension + ".xmf", std::filesystem::path(h5path).filename().string(), states, extents);
}

}  // namespace detail

void write_xdmf(const std::string& path_without_extension, const std::vector<std::pair<double, mesh::FieldMesh>>& states) {
  if (path_without_extension.empty()) invalid("path_without_extension", "must not be empty");
  std::vector<std::size_t> nodes;
  std::vector<Extent> extents;
  for (const auto& [value, m] : states) {
    nodes.push_back(m.dim == 2 || m.dim == 3 ? node_count(m) : 0);
    extents.push_back({0, nodes.back(), 0, m.dim == 2 || m.dim == 3 ? cell_count(m) : 0});
  }
  check_states(states, true, nodes);
  write_files(path_without_extension, states, extents, MPI_COMM_NULL, true);
}

H5Array read_h5_dataset(const std::string& file, const std::string& dataset) {
  H5File h5(file, H5File::Mode::read);
  H5Array out = h5.read(dataset);
  h5.close();
  return out;
}

std::vector<double> read_h5_attribute(const std::string& file, const std::string& object,
                                      const std::string& name) {
  H5File h5(file, H5File::Mode::read);
  std::vector<double> out = h5.read_attribute(object, name);
  h5.close();
  return out;
}

}  // namespace cgc::io
