// LS-imaging benchmarks (issue: LS-imaging):
//   imaging-accuracy [TRIALS] [all|tracking|tracking-distance|contacts|bound] [DIAMETER_VOX]
//                    [NOISE] [FIRST_TRIAL]  tracking and
//                              contact-normal errors on synthetic scans, D = 20, 30, 40 voxels,
//                              noise 0, 2.5 and 5 % of the contrast (histograms: CSV files in
//                              ./imaging-bench/); tracking-distance: the tracking with the
//                              previous (Distance) fit; bound: the Cramer-Rao bound of the
//                              tracking trials instead; DIAMETER_VOX / NOISE (> 0 / >= 0): only
//                              that line; FIRST_TRIAL: trials FIRST_TRIAL.. (a 1,000-trial set
//                              run in parts, each trial's seed fixed by its number);
//   imaging-segmentation [N] [SPREAD] [gac|region] [global-intensity]  a deposited specimen of
//                              N irregular grains, scanned and segmented; SPREAD > 0: grain
//                              brightness uniform in [1 - SPREAD, 1] of the contrast (mixed
//                              minerals); gac (the default) or region: the evolution;
//                              global-intensity: the image's grain intensity for every grain;
//                              blur=VOXELS: the edge blur given instead of estimated;
//   imaging-pipeline [N] [SIZE] the whole pipeline on a SIZE^3 scan of about N grains, timed,
//                              with peak memory and the projection to a Hostun-size scan.
#include "avatar/dem/box_deposition.h"
#include "avatar/dem/dem_output.h"
#include "avatar/imaging/accuracy_trials.h"
#include "avatar/imaging/image_contacts.h"
#include "avatar/imaging/scan_to_avatars.h"
#include "avatar/imaging/synthetic_scan.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace avatar::bench {

namespace {

double peakRssMb() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key)
    if (key == "VmHWM:") {
      double kb = 0.0;
      status >> kb;
      return kb / 1024.0;
    }
  return 0.0;
}

void writeHistogram(const std::string& name, const std::vector<double>& values, double binWidth) {
  std::filesystem::create_directories("imaging-bench");
  std::ofstream out("imaging-bench/" + name + ".csv");
  out << "bin_lo,bin_hi,count\n";
  const double top = values.empty() ? 0.0 : *std::max_element(values.begin(), values.end());
  for (int b = 0; b * binWidth <= top; ++b) {
    const auto n = std::count_if(values.begin(), values.end(), [&](double v) {
      return v >= b * binWidth && v < (b + 1) * binWidth;
    });
    out << b * binWidth << "," << (b + 1) * binWidth << "," << n << "\n";
  }
}

double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / double(v.size());
}

// Irregular grains deposited in a box under gravity: a packed specimen of touching grains.
std::vector<PlacedGrain> depositedSpecimen(std::size_t grains, double diameter_m) {
  AvatarOptions ao;
  ao.material.voxelSize_m = diameter_m / 16.0;
  std::vector<AvatarPtr> library;
  for (uint32_t s = 1; s <= 12; ++s) library.push_back(makeIrregularGrain(16.0, s, ao));
  BoxDepositionOptions o;
  o.grains = grains;
  o.grainsAcross = std::size_t(std::ceil(std::sqrt(double(grains) / 6.0)));
  o.contact.normalStiffness_N_m = 20.0;
  o.contact.shearStiffness_N_m = 15.0;
  o.contact.friction = 0.5;
  Simulation sim = makeBoxDeposition(library, o);
  Simulation::RunOptions ro;
  ro.steps = 15000;
  sim.run(ro);
  return placedGrains(sim);
}

// Grains moved into the scan's frame (origin at the centre of voxel 0), as the pipeline reports.
std::vector<PlacedGrain> inScanFrame(std::vector<PlacedGrain> grains,
                                     const ScanGeometry& geometry) {
  for (PlacedGrain& g : grains) g.position_m -= geometry.origin_m;
  return grains;
}

// Trial seeds: tracking trials (and their Cramer-Rao bound, which must see the same grains and
// poses) from 1000, contact trials from 2000.
constexpr uint32_t kTrackingSeed0 = 1000, kContactSeed0 = 2000;

}  // namespace

// The Cramer-Rao bound of the tracking trials' grains and poses (the same seeds), one line per
// diameter and noise level: what the measured tracking errors are compared with.
void runTrackingBound(int trials) {
  for (double d : {20.0, 30.0, 40.0})
    for (double noise : {0.025, 0.05}) {
      std::vector<double> rotation, rotation2, translation2;
      for (int s = 0; s < trials; ++s) {
        const TrackingBound b = trackingBound(trialScan(d, noise, kTrackingSeed0 + uint32_t(s)));
        rotation.push_back(b.rotation_deg);
        rotation2.push_back(b.twoScanRotation_deg);
        translation2.push_back(b.twoScanTranslation_vox);
      }
      std::printf(
          "BENCH tracking_bound diameter_vox=%.0f noise=%.3f trials=%d "
          "one_scan_rotation_deg=%.4f two_scan_rotation_deg=%.4f two_scan_translation_vox=%.4f\n",
          d, noise, trials, mean(rotation), mean(rotation2), mean(translation2));
      std::fflush(stdout);
    }
}

void runImagingAccuracy(int trials, std::string only, double onlyDiameter_vox, double onlyNoise,
                        int firstTrial) {
  if (only == "all") only.clear();
  if (only == "bound") return runTrackingBound(trials);
  // "tracking-distance": the tracking trials with the previous fit (the avatar's shell against
  // the inverted edge profile), to compare in one run.
  TrackingOptions tracking;
  if (only == "tracking-distance") {
    tracking.imageFit = TrackingOptions::ImageFit::Distance;
    only = "tracking";
  }
  const char* fitName =
      tracking.imageFit == TrackingOptions::ImageFit::Images ? "images" : "distance";
  for (double d : {20.0, 30.0, 40.0})
    for (double noise : {0.0, 0.025, 0.05}) {
      if ((onlyDiameter_vox > 0.0 && d != onlyDiameter_vox) ||
          (onlyNoise >= 0.0 && std::abs(noise - onlyNoise) > 1e-9))
        continue;
      std::vector<double> translation, rotation, ms;
      int converged = 0;
      for (int s = firstTrial; s < firstTrial + trials && only != "contacts"; ++s) {
        const TrackingTrialResult r =
            trackingTrial(trialScan(d, noise, kTrackingSeed0 + uint32_t(s)), tracking);
        translation.push_back(r.translationError_vox);
        rotation.push_back(r.rotationError_deg);
        ms.push_back(r.trackingTime_ms);
        converged += r.converged;
      }
      // A set run in parts keeps each part's histograms (named by its first trial).
      const std::string part = firstTrial > 0 ? "_from" + std::to_string(firstTrial) : "";
      char name[96];
      std::snprintf(name, sizeof(name), "tracking_d%.0f_noise%.3f", d, noise);
      if (only != "contacts") {
        writeHistogram(std::string(name) + part + "_translation_vox", translation, 0.01);
        writeHistogram(std::string(name) + part + "_rotation_deg", rotation, 0.05);
        std::printf(
            "BENCH tracking diameter_vox=%.0f noise=%.3f trials=%d translation_mean_vox=%.4f "
            "rotation_mean_deg=%.4f "
            "ms_per_grain=%.2f converged=%d fit=%s first_trial=%d\n",
            d, noise, trials, mean(translation), mean(rotation), mean(ms), converged, fitName,
            firstTrial);
        std::fflush(stdout);
      }
      for (ContactType type :
           {ContactType::ConvexConvex, ContactType::ConvexFlat, ContactType::ConvexConcave}) {
        if (only == "tracking") break;
        std::vector<double> errors;
        int failed = 0;
        for (int s = firstTrial; s < firstTrial + trials; ++s) {
          try {
            errors.push_back(
                contactNormalTrial(trialScan(d, noise, kContactSeed0 + uint32_t(s)), type));
          } catch (const std::exception&) {
            ++failed;  // the pair was not separated, or no contact found: counted, not averaged
          }
        }
        std::snprintf(name, sizeof(name), "contact_%s_d%.0f_noise%.3f",
                      contactTypeName(type).c_str(), d, noise);
        writeHistogram(name + part, errors, 0.05);
        std::printf(
            "BENCH contact_normal diameter_vox=%.0f noise=%.3f type=%s trials=%d mean_deg=%.4f "
            "failed=%d first_trial=%d\n",
            d, noise, contactTypeName(type).c_str(), trials, mean(errors), failed, firstTrial);
        std::fflush(stdout);
      }
    }
}

// How many touching pairs' surfaces the neck fit refined (neck_fit.h).
std::size_t neckFittedPairs(const ImagingResult& r) {
  return std::size_t(std::count_if(r.splits.begin(), r.splits.end(),
                                   [](const ContactSplit& c) { return c.neckFitted; }));
}

// The contact normals of a segmented packed specimen of irregular grains against the truth's:
// the true avatars' own level-set contacts (imageContacts: their proximity is not flat, they
// overlap or gap as placed), for the pairs whose both grains were matched (each the other's
// nearest centroid). The scan's contacts both ways: the pipeline's (imagedContacts, the neck
// fit where it succeeded) and the segmented avatars' level sets alone.
void scoreIrregularContacts(const std::vector<PlacedGrain>& truth,
                            const std::vector<PlacedGrain>& found, const ImagingResult& r) {
  auto nearest = [](const std::vector<PlacedGrain>& in, const Eigen::Vector3d& x) {
    std::size_t best = 0;
    for (std::size_t g = 1; g < in.size(); ++g)
      if ((in[g].position_m - x).norm() < (in[best].position_m - x).norm()) best = g;
    return best;
  };
  std::vector<long> foundOf(truth.size(), -1);
  for (std::size_t t = 0; t < truth.size(); ++t) {
    const std::size_t f = nearest(found, truth[t].position_m);
    if (nearest(truth, found[f].position_m) == t) foundOf[t] = long(f);
  }
  using PairKey = std::pair<std::size_t, std::size_t>;
  auto byPair = [](const std::vector<ImageContact>& list) {
    std::map<PairKey, Eigen::Vector3d> out;
    for (const ImageContact& c : list) out[{c.first, c.second}] = c.normal;
    return out;
  };
  const auto pipeline = byPair(imagedContacts(r)), levelSets = byPair(imageContacts(found));
  std::vector<double> neckErrors, levelSetErrors;
  std::size_t pairs = 0;
  for (const ImageContact& t : imageContacts(truth)) {
    if (foundOf[t.first] < 0 || foundOf[t.second] < 0) continue;
    ++pairs;
    const std::size_t a = std::size_t(foundOf[t.first]), b = std::size_t(foundOf[t.second]);
    const PairKey key{std::min(a, b), std::max(a, b)};
    auto angle = [&](const Eigen::Vector3d& n) {
      return std::acos(std::min(1.0, std::abs(n.dot(t.normal)))) * 180.0 / M_PI;
    };
    const auto p = pipeline.find(key), l = levelSets.find(key);
    if (p == pipeline.end() || l == levelSets.end()) continue;
    neckErrors.push_back(angle(p->second));
    levelSetErrors.push_back(angle(l->second));
  }
  auto median = [](std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  std::printf(
      "BENCH irregular_contacts truth_pairs=%zu found_pairs=%zu splits=%zu neck_fitted=%zu "
      "pipeline_mean_deg=%.4f pipeline_median_deg=%.4f level_sets_mean_deg=%.4f "
      "level_sets_median_deg=%.4f\n",
      pairs, neckErrors.size(), r.splits.size(), neckFittedPairs(r), mean(neckErrors),
      median(neckErrors), mean(levelSetErrors), median(levelSetErrors));
}

void runImagingSegmentation(std::size_t grains, double brightnessSpread,
                            const std::vector<std::string>& flags) {
  const double diameter_m = 1.2e-3, voxel_m = diameter_m / 20.0;
  std::cerr << "depositing " << grains << " grains ...\n";
  const std::vector<PlacedGrain> truth = depositedSpecimen(grains, diameter_m);
  const ScanGeometry geometry = scanGeometryAround(truth, voxel_m, 3.0);
  ScanOptions so;
  so.psfSigma_vox = 0.7;
  so.noiseFraction = 0.02;
  std::cerr << "scanning into " << geometry.dims.transpose() << " voxels ...\n";
  std::vector<ScanObject> objects = scanObjects(truth, geometry);
  std::mt19937 rng(11);
  for (ScanObject& o : objects)
    o.attenuation = 1.0 - brightnessSpread * std::uniform_real_distribution<double>(0.0, 1.0)(rng);
  const Volume scan = renderScan(objects, geometry, so);
  ImagingOptions io;
  for (const std::string& f : flags) {
    if (f == "gac") io.surface.evolution = GrainEvolution::GeodesicActiveContour;
    else if (f == "region") io.surface.evolution = GrainEvolution::RegionBased;
    else if (f == "global-intensity") io.ownGrainIntensity = false;
    else if (f.rfind("blur=", 0) == 0) io.edgeBlur_vox = std::stod(f.substr(5));
    else throw std::invalid_argument("imaging-segmentation: unknown flag '" + f + "' (gac | region | global-intensity | blur=VOXELS)");
  }
  io.progress = &std::cerr;
  const ImagingResult r = scanToAvatars(scan, io);
  std::vector<PlacedGrain> found;
  for (const ImagedGrain& g : r.grains) found.push_back(g.grain);
  const SegmentationScore s = scoreSegmentation(inScanFrame(truth, geometry), found, voxel_m);
  std::printf(
      "BENCH segmentation grains=%zu found=%zu matched_frac=%.4f volume_err_median=%.4f "
      "surface_rms_vox=%.4f brightness_spread=%.2f own_grain_intensity=%d evolution=%s edge_blur_vox=%.3f\n",
      s.truthGrains, s.foundGrains, s.matchedFraction, s.volumeErrorMedian, s.surfaceRms_vox,
      brightnessSpread, int(io.ownGrainIntensity),
      io.surface.evolution == GrainEvolution::GeodesicActiveContour ? "gac" : "region", r.phases.edgeBlur_vox);
  scoreIrregularContacts(inScanFrame(truth, geometry), found, r);
}

void runImagingContacts(int across) {
  // Irregular grains of D = 30 voxels on a lattice 0.9 D apart (random orientations: touching and
  // overlapping neighbours), the contact fabric of all pairs; best of three runs.
  AvatarOptions ao;
  ao.material.voxelSize_m = 1e-5;
  std::vector<AvatarPtr> library;
  for (uint32_t s = 1; s <= 4; ++s) library.push_back(makeIrregularGrain(30.0, s, ao));
  std::vector<PlacedGrain> grains;
  std::mt19937 rng(3);
  std::normal_distribution<double> n;
  const double spacing_m = 0.9 * library[0]->equivalentDiameter_vox() * ao.material.voxelSize_m;
  for (int i = 0; i < across; ++i)
    for (int j = 0; j < across; ++j)
      for (int k = 0; k < across; ++k)
        grains.push_back({library[grains.size() % library.size()], Eigen::Vector3d(i, j, k) * spacing_m,
                          Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized()});
  double best = 1e300;
  std::size_t contacts = 0;
  for (int r = 0; r < 3; ++r) {
    const auto start = std::chrono::steady_clock::now();
    contacts = imageContacts(grains).size();
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::printf("BENCH image_contacts grains=%zu contacts=%zu wall_s=%.3f ms_per_contact=%.2f\n", grains.size(),
              contacts, best, 1e3 * best / double(std::max<std::size_t>(contacts, 1)));
}

void runImagingPipeline(std::size_t grains, int size) {
  // Grains on a jittered lattice (random orientations, neighbours a few percent apart or
  // touching): the same work as a packed scan without a long deposition.
  const double d_vox = std::cbrt(0.6 * double(size) * size * size / double(grains) * 6.0 / M_PI);
  const double voxel_m = 1e-5;
  AvatarOptions ao;
  ao.material.voxelSize_m = voxel_m;
  std::vector<AvatarPtr> library;
  for (uint32_t s = 1; s <= 12; ++s) library.push_back(makeIrregularGrain(d_vox, s, ao));
  const int across = int(std::round(std::cbrt(double(grains))));
  const double spacing = double(size) / across;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> n;
  std::vector<PlacedGrain> specimen;
  for (int k = 0; k < across; ++k)
    for (int j = 0; j < across; ++j)
      for (int i = 0; i < across; ++i) {
        const Eigen::Vector3d centre = (Eigen::Vector3d(i, j, k).array() + 0.5).matrix() * spacing +
                                       0.04 * spacing * Eigen::Vector3d(u(rng), u(rng), u(rng));
        const Eigen::Quaterniond q =
            Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
        specimen.push_back({library[specimen.size() % library.size()], centre * voxel_m, q});
      }
  ScanGeometry geometry;
  geometry.dims = Eigen::Vector3i::Constant(size);
  geometry.voxelSize_m = voxel_m;
  ScanOptions so;
  so.psfSigma_vox = 0.7;
  so.noiseFraction = 0.02;
  std::cerr << "scanning " << specimen.size() << " grains (D = " << d_vox << " voxels) into "
            << size << "^3 ...\n";
  const auto renderStart = std::chrono::steady_clock::now();
  const Volume scan = renderScan(scanObjects(specimen, geometry), geometry, so);
  const double render =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - renderStart).count();
  ImagingOptions io;
  io.progress = &std::cerr;
  const auto start = std::chrono::steady_clock::now();
  const ImagingResult r = scanToAvatars(scan, io);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double hostun = 750.0 * 750.0 * 1500.0 / (double(size) * size * size);
  std::printf(
      "BENCH pipeline size=%d grains=%zu found=%zu wall_s=%.1f peak_rss_mb=%.0f "
      "hostun_projected_s=%.0f "
      "hostun_projected_rss_mb=%.0f render_s=%.1f splits=%zu neck_fitted=%zu\n",
      size, specimen.size(), r.grains.size(), wall, peakRssMb(), wall * hostun,
      peakRssMb() * hostun, render, r.splits.size(), neckFittedPairs(r));
}

}  // namespace avatar::bench
