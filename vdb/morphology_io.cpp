#include "avatar/vdb/morphology_io.h"

#include "avatar/vdb/atomic_file.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

namespace avatar {

namespace {

/// The numbers on one line; throws naming the line when it is missing or holds the wrong count.
std::vector<double> numbersOnLine(std::istream& in, const std::string& path, int lineNo,
                                  const char* what, long expected) {
  std::string line;
  if (!std::getline(in, line))
    throwFileError(path, "line " + std::to_string(lineNo) + " (" + what + ") is missing: the file is truncated");
  std::istringstream ss(line);
  std::vector<double> out;
  if (expected > 0) out.reserve(std::size_t(expected));
  std::string token;
  while (ss >> token) {
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (end == token.c_str() || *end != '\0')
      throwFileError(path, "line " + std::to_string(lineNo) + " (" + what + "): '" + token + "' is not a number");
    if (!std::isfinite(v))
      throwFileError(path, "line " + std::to_string(lineNo) + " (" + what + ") holds a NaN or infinite value");
    out.push_back(v);
  }
  if (expected >= 0 && long(out.size()) != expected)
    throwFileError(path, "line " + std::to_string(lineNo) + " (" + what + ") holds " +
                             std::to_string(out.size()) + " values, expected " + std::to_string(expected));
  return out;
}

}  // namespace

AvatarPtr readMorphology(const std::string& path, const AvatarOptions& options) {
  std::ifstream in(path);
  if (!in) throwFileError(path, "cannot open the morphology file");
  numbersOnLine(in, path, 1, "mass", 1);
  numbersOnLine(in, path, 2, "principal moments", 3);
  numbersOnLine(in, path, 3, "centroid", 3);
  const double n = numbersOnLine(in, path, 4, "node count", 1)[0];
  if (n < 0 || n != std::floor(n)) throwFileError(path, "line 4 (node count) must be a non-negative integer");
  const std::vector<double> coords = numbersOnLine(in, path, 5, "node coordinates", long(3 * n));
  numbersOnLine(in, path, 6, "bounding radius", 1);
  const std::vector<double> dims = numbersOnLine(in, path, 7, "grid dimensions", 3);
  for (double d : dims)
    if (d < 2 || d != std::floor(d) || d > 4096)
      throwFileError(path, "line 7 (grid dimensions) must be three integers between 2 and 4096");
  const Eigen::Vector3i dim(static_cast<int>(dims[0]), static_cast<int>(dims[1]), static_cast<int>(dims[2]));
  DenseSdf sdf(Eigen::Vector3i::Zero(), dim, 0.f);
  const std::vector<double> values = numbersOnLine(in, path, 8, "level-set values", long(dim.prod()));
  for (std::size_t v = 0; v < values.size(); ++v) sdf.values[v] = float(values[v]);
  std::vector<Eigen::Vector3f> nodes(static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < nodes.size(); ++i)
    nodes[i] = Eigen::Vector3f(float(coords[3 * i]), float(coords[3 * i + 1]), float(coords[3 * i + 2]));
  try {
    return makeDenseSdfAvatar(sdf, options, nodes);
  } catch (const std::exception& e) {
    throwFileError(path, e.what());
  }
}

void writeMorphology(const std::string& path, const Avatar& avatar) {
  const DenseSdf dense = avatar.field().toDense();
  const MassProperties& mp = avatar.massProperties();
  writeFileAtomically(path, [&](const std::string& tmp) {
    std::FILE* f = std::fopen(tmp.c_str(), "w");
    if (!f) throwFileError(path, "cannot create the file");
    // Grid coordinates of the morphology file start at the dense box's first voxel.
    const Eigen::Vector3f c = avatar.originIndex() - dense.lo.cast<float>();
    std::fprintf(f, "%.17g\n", mp.volume_vox3);
    std::fprintf(f, "%.17g %.17g %.17g\n", mp.principalMoments_vox5.x(), mp.principalMoments_vox5.y(),
                 mp.principalMoments_vox5.z());
    std::fprintf(f, "%.9g %.9g %.9g\n", double(c.x()), double(c.y()), double(c.z()));
    std::fprintf(f, "%zu\n", avatar.nodeCount());
    for (std::size_t n = 0; n < avatar.nodeCount(); ++n) {
      const Eigen::Vector3f p = avatar.node(n);
      std::fprintf(f, "%s%.9g %.9g %.9g", n ? " " : "", double(p.x()), double(p.y()), double(p.z()));
    }
    std::fprintf(f, "\n%.9g\n", double(avatar.boundingRadius_vox()));
    std::fprintf(f, "%d %d %d\n", dense.dims.x(), dense.dims.y(), dense.dims.z());
    for (std::size_t v = 0; v < dense.values.size(); ++v)
      std::fprintf(f, "%s%.9g", v ? " " : "", double(dense.values[v]));
    std::fprintf(f, "\n");
    if (std::fclose(f) != 0) throwFileError(path, "write failed (disk full?)");
  });
}

}  // namespace avatar
