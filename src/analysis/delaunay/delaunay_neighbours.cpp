#include "avatar/dem/analysis/delaunay/delaunay_neighbours.h"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>

namespace avatar {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_3<int, Kernel>;
using DataStructure =
    CGAL::Triangulation_data_structure_3<VertexBase,
                                         CGAL::Delaunay_triangulation_cell_base_3<Kernel>>;
using Triangulation = CGAL::Delaunay_triangulation_3<Kernel, DataStructure>;

}  // namespace

DelaunayNeighbourhoods delaunayNeighbourhoods(const std::vector<Eigen::Vector3d>& points) {
  DelaunayNeighbourhoods out;
  out.neighbours.resize(points.size());
  out.onHull.assign(points.size(), false);
  std::vector<std::pair<Kernel::Point_3, int>> input;
  input.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    input.emplace_back(Kernel::Point_3(points[i].x(), points[i].y(), points[i].z()),
                       static_cast<int>(i));
  // The range insertion sorts spatially first (fast), and keeps the first of coinciding points.
  Triangulation t(input.begin(), input.end());
  if (t.dimension() < 3) return out;
  for (auto e = t.finite_edges_begin(); e != t.finite_edges_end(); ++e) {
    const int i = e->first->vertex(e->second)->info();
    const int j = e->first->vertex(e->third)->info();
    out.neighbours[i].push_back(j);
    out.neighbours[j].push_back(i);
  }
  std::vector<Triangulation::Vertex_handle> hull;
  t.adjacent_vertices(t.infinite_vertex(), std::back_inserter(hull));
  for (const auto& v : hull) out.onHull[v->info()] = true;
  for (auto c = t.finite_cells_begin(); c != t.finite_cells_end(); ++c)
    out.tetrahedra.push_back(
        {c->vertex(0)->info(), c->vertex(1)->info(), c->vertex(2)->info(), c->vertex(3)->info()});
  for (auto& n : out.neighbours) std::sort(n.begin(), n.end());
  return out;
}

}  // namespace avatar
