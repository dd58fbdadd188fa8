#include "avatar/vdb/mesh_io.h"

#include "avatar/vdb/atomic_file.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>

namespace avatar {

namespace {

bool endsWith(std::string s, const std::string& suffix) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

TriangleMesh readStl(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throwFileError(path, "cannot open the mesh file");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  TriangleMesh mesh;
  if (bytes.size() >= 84) {
    uint32_t n;
    std::memcpy(&n, bytes.data() + 80, 4);
    if (bytes.size() == 84 + std::size_t(n) * 50) {
      for (uint32_t t = 0; t < n; ++t) {
        const char* p = bytes.data() + 84 + std::size_t(t) * 50 + 12;
        std::array<int, 3> tri;
        for (int c = 0; c < 3; ++c) {
          float xyz[3];
          std::memcpy(xyz, p + 12 * c, 12);
          mesh.vertices.emplace_back(xyz[0], xyz[1], xyz[2]);
          tri[std::size_t(c)] = int(mesh.vertices.size()) - 1;
        }
        mesh.triangles.push_back(tri);
      }
      return mesh;
    }
  }
  std::istringstream ss(bytes);
  std::string word;
  std::vector<Eigen::Vector3d> corners;
  bool sawSolid = false;
  while (ss >> word) {
    if (word == "solid") sawSolid = true;
    if (word != "vertex") continue;
    Eigen::Vector3d v;
    if (!(ss >> v.x() >> v.y() >> v.z())) throwFileError(path, "an STL 'vertex' line does not hold three numbers");
    corners.push_back(v);
  }
  if (!sawSolid || corners.empty())
    throwFileError(path, "neither a binary STL (size must be 84 + 50 n bytes) nor an ASCII STL");
  if (corners.size() % 3 != 0) throwFileError(path, "ASCII STL: the vertex count is not a multiple of 3");
  for (std::size_t c = 0; c < corners.size(); c += 3) {
    mesh.vertices.insert(mesh.vertices.end(), corners.begin() + long(c), corners.begin() + long(c) + 3);
    mesh.triangles.push_back({int(c), int(c + 1), int(c + 2)});
  }
  return mesh;
}

TriangleMesh readObj(const std::string& path) {
  std::ifstream in(path);
  if (!in) throwFileError(path, "cannot open the mesh file");
  TriangleMesh mesh;
  std::string line;
  int lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    std::istringstream ss(line);
    std::string tag;
    ss >> tag;
    if (tag == "v") {
      Eigen::Vector3d v;
      if (!(ss >> v.x() >> v.y() >> v.z()))
        throwFileError(path, "line " + std::to_string(lineNo) + ": 'v' needs three numbers");
      mesh.vertices.push_back(v);
    } else if (tag == "f") {
      std::vector<int> ids;
      std::string corner;
      while (ss >> corner) {
        const int id = std::atoi(corner.substr(0, corner.find('/')).c_str());
        const int resolved = id < 0 ? int(mesh.vertices.size()) + id : id - 1;
        if (id == 0 || resolved < 0 || resolved >= int(mesh.vertices.size()))
          throwFileError(path, "line " + std::to_string(lineNo) + ": face refers to a vertex that does not exist");
        ids.push_back(resolved);
      }
      if (ids.size() < 3) throwFileError(path, "line " + std::to_string(lineNo) + ": a face needs 3 corners");
      for (std::size_t k = 1; k + 1 < ids.size(); ++k) mesh.triangles.push_back({ids[0], ids[k], ids[k + 1]});
    }
  }
  return mesh;
}

}  // namespace

TriangleMesh readMesh(const std::string& path, double scale) {
  TriangleMesh mesh;
  if (endsWith(path, ".stl"))
    mesh = readStl(path);
  else if (endsWith(path, ".obj"))
    mesh = readObj(path);
  else
    throwFileError(path, "unknown mesh format: use .stl or .obj");
  if (mesh.triangles.empty()) throwFileError(path, "the mesh has no triangles");
  mesh = weldVertices(mesh);
  for (Eigen::Vector3d& v : mesh.vertices) v *= scale;
  return mesh;
}

}  // namespace avatar
