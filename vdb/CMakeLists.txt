# avatar_vdb: avatars as level sets (compact in-memory field, OpenVDB exchange), mass properties,
# surface nodes, builders and file formats. The lowest layer: depends on no other avatar target.
add_library(avatar_vdb
  atomic_file.cpp
  avatar.cpp
  avatar_builders.cpp
  avatar_io.cpp
  float_grid.cpp
  inside_extent.cpp
  level_set_mesh.cpp
  mass_properties.cpp
  mesh_io.cpp
  morphology_io.cpp
  sparse_sdf.cpp
  surface_nodes.cpp
  triangle_mesh.cpp
  vdb_file.cpp
  version.cpp)
add_library(avatar::vdb ALIAS avatar_vdb)
target_include_directories(avatar_vdb PUBLIC
  $<BUILD_INTERFACE:${AVATAR_BUILD_INCLUDE}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(avatar_vdb PUBLIC OpenVDB::openvdb TBB::tbb Eigen3::Eigen PRIVATE avatar_warnings)
add_subdirectory(shape)
