#pragma once
// A Gmsh .msh file checked whole before PETSc's reader sees it: that reader waits forever for an
// end tag at the end of a file cut short, and reads past its arrays for an element on a node
// the file does not have. Here a truncated or damaged file becomes one message saying where.
#include <istream>

namespace cgc::io {

// Reads the whole of `in` (an ASCII .msh) and returns its major format, 2 (2.2) or 4 (4.1).
// Throws std::runtime_error, saying what is wrong, unless: the $MeshFormat header is there
// (ASCII, 2.2 or 4.1); every section is closed by its end tag; $Nodes lists as many nodes as it
// says, with numbers for coordinates; $Elements follows it and lists as many elements as it
// says, each of a type cgc knows, on as many nodes of $Nodes as its type has.
int checked_gmsh_format(std::istream& in);

}  // namespace cgc::io
