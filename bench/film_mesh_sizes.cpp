// The indent scene's film mesh for apps/indent's mesh options, built and measured without a
// solve: cells, nodes, dofs (dim per node, the fixed ones included), the node count the memory
// estimate uses, and the mesh quality summary.json reports. For bench/results/refinement.md.
//
// Usage: bench_film_mesh_sizes [-indenter cone] [-mesh N] [-refine_h h] [-refine_radius R]
//        [-refine_depth D] [-segment W]
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "cgc/mesh/mesh_quality.hpp"
#include "cgc/scene/scene_mesh.hpp"

int main(int argc, char** argv) {
  cgc::scene::IndentMeshOptions o;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    const double value = std::atof(argv[i + 1]);
    if (key == "-indenter") o.axisymmetric = std::strcmp(argv[i + 1], "cone") == 0;
    else if (key == "-mesh") o.elements_per_R0 = static_cast<int>(value);
    else if (key == "-refine_h") o.refine_h = value;
    else if (key == "-refine_radius") o.refine_radius = value;
    else if (key == "-refine_depth") o.refine_depth = value;
    else if (key == "-segment") o.width = value;
    else {
      std::fprintf(stderr, "bench_film_mesh_sizes: unknown option %s\n", argv[i]);
      return 1;
    }
  }
  const cgc::mesh::CellMesh m = cgc::scene::indent_scene_mesh(o);
  const cgc::mesh::MeshQuality q = cgc::mesh::mesh_quality(m);
  std::printf("cells %d nodes %d dofs %d estimated_nodes %lld aspect %.3g min_scaled_jacobian %.3g\n", m.num_cells(),
              m.num_nodes(), m.num_nodes() * m.dim, cgc::scene::indent_scene_nodes(o), q.max_aspect_ratio,
              q.min_scaled_jacobian);
  return 0;
}
