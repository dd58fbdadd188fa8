# avatar_shape: shape statistics (CGAL convex hull) and the Sand Atlas-matched grain generator.
# CGAL is kept in this one target (it adds -frounding-math to whatever links it).
find_package(CGAL 5.5 REQUIRED)
add_library(avatar_shape shape_statistics.cpp sand_atlas.cpp sand_grains.cpp)
add_library(avatar::shape ALIAS avatar_shape)
target_link_libraries(avatar_shape PUBLIC avatar_vdb PRIVATE CGAL::CGAL avatar_warnings)
