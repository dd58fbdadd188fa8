# avatar_delaunay: CGAL's 3-D Delaunay triangulation of grain centroids (neighbourhoods for the
# best-fit strain). CGAL stays in this one target.
find_package(CGAL 5.5 REQUIRED)
add_library(avatar_delaunay delaunay_neighbours.cpp)
add_library(avatar::delaunay ALIAS avatar_delaunay)
target_link_libraries(avatar_delaunay PUBLIC avatar_vdb PRIVATE CGAL::CGAL avatar_warnings)
