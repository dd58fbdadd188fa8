// avatar sand: irregular grains whose shape statistics match a Sand Atlas table.
#include "cli_args.h"
#include "print_avatar.h"
#include "verbs.h"

#include "avatar/vdb/avatar_io.h"
#include "avatar/vdb/shape/sand_grains.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

namespace avatar::cli {

int runSand(int argc, char** argv) {
  const Args args(argc, argv, 2, {});
  if (args.positional().size() != 1) throw UsageError("give one Sand Atlas table (.csv)");
  const std::vector<SandAtlasGrain> table = readSandAtlas(args.positional()[0]);
  const int count = int(args.number("count", "grains", true, 10.0));
  const double diameter = args.number("diameter", "voxels", true, 20.0);
  AvatarOptions options;
  options.material.voxelSize_m = args.number("voxel-size", "metres per voxel", true);
  options.material.density_kg_m3 = args.number("density", "kg/m3", true, 2650.0);
  const uint64_t seed = uint64_t(args.number("seed", "integer", false, 1.0));
  const std::string dir = args.text("o");
  std::filesystem::create_directories(dir);
  std::cerr << "calibrating on " << table.size() << " grains of " << args.positional()[0]
            << " ...\n";
  const SandGrainModel model = calibrateSandGrains(table, 16, seed);
  std::vector<double> f, e, s, c;
  for (int g = 0; g < count; ++g) {
    const AvatarPtr a = makeSandGrain(model, diameter, seed * 1000003ull + uint64_t(g), options);
    char name[64];
    std::snprintf(name, sizeof(name), "/grain_%05d.vdb", g);
    writeAvatarVdb(dir + name, *a);
    printAvatar(std::cout, dir + name, *a);
    const ShapeStatistics st = shapeStatistics(*a);
    f.push_back(st.flatness);
    e.push_back(st.elongation);
    s.push_back(st.sphericity);
    c.push_back(st.convexity);
  }
  const ShapeMedians t = medians(table);
  std::printf("SAND table=%s grains=%d roughness=%.4f spectral_slope=%.1f\n",
              args.positional()[0].c_str(), count, model.roughness, model.spectralSlope);
  std::printf(
      "SAND median flatness=%.3f (table %.3f) elongation=%.3f (%.3f) sphericity=%.3f (%.3f) "
      "convexity=%.3f (%.3f)\n",
      median(f), t.flatness, median(e), t.elongation, median(s), t.sphericity, median(c),
      t.convexity);
  return 0;
}

}  // namespace avatar::cli
