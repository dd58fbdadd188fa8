// Triangle meshes from STL (ASCII or binary) and Wavefront OBJ files.
#pragma once

#include "avatar/vdb/triangle_mesh.h"

#include <string>

namespace avatar {

/// Reads .stl or .obj (by extension), welds duplicate vertices, and scales coordinates by `scale`
/// (e.g. mesh unit in metres / voxel size in metres, to get voxels). Errors name the file.
TriangleMesh readMesh(const std::string& path, double scale = 1.0);

}  // namespace avatar
