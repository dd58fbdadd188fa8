#include "avatar/dem/diagnose/grain_library.h"

#include "avatar/dem/box_deposition.h"
#include "avatar/dem/specimen_folder.h"
#include "avatar/vdb/avatar_builders.h"
#include "avatar/vdb/shape/sand_grains.h"
#include "avatar/vdb/shape/shape_statistics.h"

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

namespace avatar {

namespace fs = std::filesystem;

namespace {

bool holdsAvatars(const fs::path& dir) {
  if (!fs::is_directory(dir)) return false;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().extension() == ".vdb") return true;
  return false;
}

// The avatar files of a folder in the order of their ids (readAvatarFolder's map order).
std::vector<fs::path> avatarFiles(const std::string& dir) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().extension() == ".vdb") files.push_back(entry.path());
  std::sort(files.begin(), files.end(),
            [](const fs::path& a, const fs::path& b) { return a.stem() < b.stem(); });
  return files;
}

// FNV-1a, 64 bits: a content fingerprint, not a cryptographic hash (nothing here is adversarial).
// Written out because neither the standard library (std::hash is unspecified across builds) nor
// the project's dependencies offer a stable byte hash.
void fnv1a(uint64_t& h, const std::string& bytes) {
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
}

std::string fileBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot be read");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

std::string givenAvatarFolder(const std::string& dir) {
  if (!fs::is_directory(dir)) throw std::runtime_error(dir + ": no such avatar folder");
  if (!holdsAvatars(dir) && holdsAvatars(fs::path(dir) / "avatars"))
    return (fs::path(dir) / "avatars").string();
  return dir;
}

std::vector<AvatarPtr> diagnosisGrains(const GrainSource& grains, std::size_t count, double d50_m,
                                       double voxelsPerDiameter, double density_kg_m3) {
  const std::string& shape = grains.shape;
  if (shape != "sphere" && shape != "irregular" && shape != "sand" && shape != "given")
    throw std::invalid_argument("DEM simulator: shape " + shape + " (" + kGrainShapes + ")");
  if (isTheSandsGrains(shape) && grains.source.empty())
    throw std::invalid_argument("DEM simulator: shape " + shape + " needs its " +
                                (shape == "sand" ? "Sand Atlas table" : "avatar folder"));
  std::vector<AvatarPtr> library;
  if (shape == "given") {
    // .vdb only: a morphology file (ID.txt) carries no voxel size.
    const std::string dir = givenAvatarFolder(grains.source);
    for (const auto& [id, avatar] :
         readAvatarFolder(dir, {nullptr, "a voxel size: give the avatars as .vdb files"}))
      library.push_back(avatar);
    return library;
  }
  AvatarOptions ao;
  ao.material.voxelSize_m = d50_m / voxelsPerDiameter;
  ao.material.density_kg_m3 = density_kg_m3;
  SandGrainModel sand;
  if (shape == "sand") {
    sand = calibrateSandGrains(readSandAtlas(grains.source), 16, 1);  // throws naming the file
  }
  for (std::size_t k = 0; k < count; ++k) {
    // D50 (1 +- 0.18): equal spheres crystallise in a small periodic cell; the other shapes are
    // graded alike, so that a change of shape changes the shape alone.
    const double d =
        voxelsPerDiameter * (count > 1 ? 0.82 + 0.36 * double(k) / double(count - 1) : 1.0);
    const auto seed = uint32_t(k + 1);
    library.push_back(shape == "sphere"      ? makeSphereAvatar(d, ao)
                      : shape == "irregular" ? makeIrregularGrain(d, seed, ao)
                                             : makeSandGrain(sand, d, seed, ao));
  }
  return library;
}

std::string grainSourceFingerprint(const GrainSource& grains) {
  if (!isTheSandsGrains(grains.shape)) return "";
  uint64_t h = 0xcbf29ce484222325ull;
  if (grains.shape == "sand") {
    fnv1a(h, fileBytes(grains.source));
  } else {
    for (const fs::path& file : avatarFiles(givenAvatarFolder(grains.source))) {
      fnv1a(h, file.filename().string());
      fnv1a(h, fileBytes(file));
    }
  }
  char text[24];
  std::snprintf(text, sizeof(text), "%016" PRIx64, h);
  return text;
}

std::string grainLibraryNote(const GrainSource& grains, const std::vector<AvatarPtr>& library,
                             double d50_m, double voxelsPerDiameter) {
  if (!isTheSandsGrains(grains.shape)) return "";
  std::vector<double> f, e, s, c;
  for (const AvatarPtr& a : library) {
    const ShapeStatistics st = shapeStatistics(*a);
    f.push_back(st.flatness);
    e.push_back(st.elongation);
    s.push_back(st.sphericity);
    c.push_back(st.convexity);
  }
  std::ostringstream note;
  note << "note: " << library.size() << " distinct grains, "
       << (grains.shape == "sand" ? "generated to the shape statistics of the Sand Atlas table "
                                  : "the avatars of ")
       << grains.source << "; simulated medians: flatness " << median(f) << ", elongation "
       << median(e) << ", sphericity " << median(s) << ", convexity " << median(c);
  if (grains.shape == "sand") {
    const ShapeMedians t = medians(readSandAtlas(grains.source));
    note << " (table: " << t.flatness << ", " << t.elongation << ", " << t.sphericity << ", "
         << t.convexity << "; D50 " << d50_m << " m, " << voxelsPerDiameter << " voxels across)";
  }
  return note.str() + "\n";
}

}  // namespace avatar
