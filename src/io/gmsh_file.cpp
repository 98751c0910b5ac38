#include "cgc/io/gmsh_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace cgc::io {

namespace {

[[noreturn]] void damaged(const std::string& what) { throw std::runtime_error(what); }

// A count read from a section: a number >= 0.
long count_in(std::istream& in, const char* what) {
  long n = -1;
  if (!(in >> n) || n < 0) damaged(std::string("$") + what + ": a count that is no number >= 0 (damaged)");
  return n;
}

// The nodes of the element types cgc may meet (Gmsh's numbering: first- and second-order
// lines, triangles, quadrangles, tetrahedra, hexahedra, prisms, pyramids; points); -1 for others.
int nodes_of_type(long type) {
  static const std::map<long, int> nodes = {{1, 2}, {2, 3}, {3, 4}, {4, 4}, {5, 8}, {6, 6}, {7, 5}, {8, 3},
                                            {9, 6}, {10, 9}, {11, 10}, {12, 27}, {15, 1}, {16, 8}, {17, 20}};
  const auto it = nodes.find(type);
  return it == nodes.end() ? -1 : it->second;
}

// The node tags of $Nodes. 2.2: n, then n lines "tag x y z". 4.1: "blocks n min max", then per
// block "dim entity parametric k", its k tags and k coordinate lines (3 numbers, + dim if
// parametric).
std::set<long> node_tags(std::istream& in, int major) {
  std::set<long> tags;
  const long blocks = major == 2 ? 1 : count_in(in, "Nodes"), n = count_in(in, "Nodes");
  long listed = 0, ignored = 0;
  if (major == 4) in >> ignored >> ignored;  // (the least and largest tag)
  for (long b = 0; b < blocks; ++b) {
    long dim = 0, parametric = 0, k = n;
    if (major == 4 && !(in >> dim >> ignored >> parametric >> k)) damaged("$Nodes: a block header that is not 4 numbers (damaged)");
    std::vector<long> block(k);
    for (long& tag : block) {
      if (!(in >> tag)) damaged(in.eof() ? "$Nodes: fewer nodes than it says (damaged)" : "$Nodes: a node tag that is no number (damaged)");
      if (major == 2) {
        double x[3];
        if (!(in >> x[0] >> x[1] >> x[2]) || !std::isfinite(x[0] + x[1] + x[2]))
          damaged("$Nodes: node " + std::to_string(tag) + " has coordinates that are not 3 numbers (damaged)");
      }
    }
    for (long i = 0; major == 4 && i < k * (3 + (parametric ? dim : 0)); ++i) {
      double x;
      if (!(in >> x) || !std::isfinite(x)) damaged("$Nodes: a coordinate that is no number (damaged)");
    }
    tags.insert(block.begin(), block.end());
    listed += k;
  }
  std::string more;
  if (listed != n || in >> more) damaged("$Nodes: says " + std::to_string(n) + " nodes, lists another number (damaged)");
  return tags;
}

// One element's line: its tag, then (2.2) its type, tag count and tags, then its nodes; each
// node among `tags`, as many as its type has.
void check_element(const std::string& line, int major, long type, const std::set<long>& tags) {
  std::istringstream in(line);
  std::vector<long> v;
  for (long x; in >> x;) v.push_back(x);
  std::string rest;
  in.clear();
  size_t first = 1;
  const bool typed = major == 4 || v.size() >= 3;  // (2.2: the tag, the type, the number of tags)
  if (major == 2 && typed) type = v[1], first = 3 + static_cast<size_t>(std::max(0L, v[2]));
  const long expected = nodes_of_type(type);
  if (typed && expected < 0)
    damaged("$Elements: element type " + std::to_string(type) + " is none that cgc reads (damaged, or not a first- or second-order type)");
  if (!typed || in >> rest || v.size() != first + static_cast<size_t>(expected))
    damaged("$Elements: the element line \"" + line + "\" does not list the nodes of its type (damaged)");
  for (size_t i = first; i < v.size(); ++i)
    if (!tags.count(v[i]))
      damaged("$Elements: element " + std::to_string(v[0]) + " is on node " + std::to_string(v[i]) + ", which $Nodes does not list");
}

// $Elements. 2.2: n, then n element lines. 4.1: "blocks n min max", then per block "dim entity
// type k" and k element lines.
void check_elements(std::istream& in, int major, const std::set<long>& tags) {
  const long blocks = major == 2 ? 1 : count_in(in, "Elements"), n = count_in(in, "Elements");
  long listed = 0, ignored = 0, type = 0;
  if (major == 4) in >> ignored >> ignored;
  for (long b = 0; b < blocks; ++b) {
    long k = n;
    if (major == 4 && !(in >> ignored >> ignored >> type >> k)) damaged("$Elements: a block header that is not 4 numbers (damaged)");
    std::string line;
    std::getline(in, line);  // (the rest of the count's line)
    for (long i = 0; i < k; ++i) {
      if (!std::getline(in, line)) damaged("$Elements: fewer elements than it says (damaged)");
      check_element(line, major, type, tags);
    }
    listed += k;
  }
  std::string more;
  if (listed != n || in >> more) damaged("$Elements: says " + std::to_string(n) + " elements, lists another number (damaged)");
}

// The header's "version type size"; the major format.
int format_of(std::istream& in) {
  std::string tag;
  double version = 0;
  int type = -1;
  in >> tag >> version >> type;
  if (!in || tag != "$MeshFormat") damaged("not a Gmsh .msh file (no $MeshFormat header)");
  const long v10 = std::lround(10 * version);
  if (v10 != 22 && v10 != 41) {
    char v[32];
    std::snprintf(v, sizeof v, "%g", version);
    damaged(std::string("format ") + v + "; cgc reads formats 2.2 and 4.1 (Gmsh: -format msh22 or msh41)");
  }
  if (type != 0) damaged("binary .msh; save it as ASCII");
  return static_cast<int>(v10 / 10);
}

}  // namespace

int checked_gmsh_format(std::istream& in) {
  const int major = format_of(in);
  std::string line, open = "MeshFormat", body;  // the section open ("" between sections), its lines
  std::set<long> nodes;
  std::set<std::string> closed;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] != '$') {
      if (!open.empty()) body += line + "\n";
      continue;
    }
    line.erase(line.find_last_not_of(" \t\r") + 1);
    if (open.empty()) {
      if (line.compare(0, 4, "$End") == 0) damaged(line + " ends no section (damaged)");
      open = line.substr(1), body.clear();
      continue;
    }
    if (line != "$End" + open) damaged("section $" + open + " is not closed by $End" + open + " but by " + line + " (damaged)");
    std::istringstream section(body);
    if (open == "Nodes") nodes = node_tags(section, major);
    if (open == "Elements" && !closed.count("Nodes")) damaged("$Elements before $Nodes");
    if (open == "Elements") check_elements(section, major, nodes);
    closed.insert(open);
    open.clear();
  }
  if (!open.empty()) damaged("section $" + open + " has no $End" + open + ": the file is cut short (truncated?)");
  if (!closed.count("Elements")) damaged("no $Elements section");
  return major;
}

}  // namespace cgc::io
