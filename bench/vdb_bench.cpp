// The vdb suite: memory per avatar, phi + grad sampling speed against a dense float array,
// normal accuracy and mass properties. Prints one `BENCH <name> key=value ...` line each.
#include "avatar/dem/resident_memory.h"

#include "avatar/vdb/avatar_builders.h"

#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <vector>

namespace avatar::bench {

namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

/// The same 20-value stencil on a dense float array: the baseline the sparse field is held to.
struct DenseSampler {
  DenseSdf dense;
  PhiGrad sample(float x, float y, float z) const {
    return sampleStencil(
        [this](int i, int j, int k, float& v) {
          if (!dense.contains(i, j, k)) { v = 5.f; return false; }
          v = dense.values[dense.linear(i, j, k)];
          return true;
        },
        x, y, z);
  }
};

/// Query points: another grain's nodes pressed 0.3 voxel into this one, in node order.
std::vector<Eigen::Vector3f> contactQueries(const Avatar& a) {
  std::vector<Eigen::Vector3f> q;
  for (const Eigen::Vector3f& n : a.nodes()) q.push_back(n * (1.f - 0.3f / n.norm()) + a.originIndex());
  return q;
}

void memory(double diameter, int count) {
  // Distinct avatar objects: `unique` shapes built (diameters spread by +-2 %), then copied so
  // that every avatar owns its memory as a simulation of `count` distinct grains would.
  const int unique = 40;
  std::vector<AvatarPtr> built;
  for (int u = 0; u < unique; ++u) built.push_back(makeSphereAvatar(diameter * (0.98 + 0.04 * u / unique)));
  std::size_t structureBytes = 0;
  for (const AvatarPtr& a : built) structureBytes += a->memoryBytes();
  malloc_trim(0);  // hand freed build memory back, so that the copies below grow the RSS
  const std::size_t before = residentBytes();
  std::vector<std::unique_ptr<Avatar>> copies;
  copies.reserve(std::size_t(count));
  for (int i = 0; i < count; ++i) copies.push_back(std::make_unique<Avatar>(*built[std::size_t(i % unique)]));
  const std::size_t after = residentBytes();
  std::printf("BENCH avatar_memory diameter_vox=%g bytes_per_avatar=%zu rss_bytes_per_avatar=%zu avatars=%d\n",
              diameter, structureBytes / unique, (after - before) / std::size_t(count), count);
}

/// Sum of phi + grad_x over one sweep of the query points (summing both keeps the compiler from
/// dropping the gradient).
template <class Sampler>
double sweep(Sampler& s, const std::vector<Eigen::Vector3f>& q) {
  double sum = 0.0;
  for (const Eigen::Vector3f& p : q) {
    const PhiGrad g = s.sample(p.x(), p.y(), p.z());
    sum += g.phi + g.grad[0];
  }
  return sum;
}

/// Nanoseconds per sample of `oneSweep` (which samples `perSweep` points), minimum over 5 trials
/// of 2000 sweeps: the machine is noisy.
template <class OneSweep>
double nsPerSample(const OneSweep& oneSweep, std::size_t perSweep, double& sink) {
  double best = 1e9;
  for (int trial = 0; trial < 5; ++trial) {
    const auto t0 = Clock::now();
    for (int r = 0; r < 2000; ++r) sink += oneSweep();
    best = std::min(best, seconds(t0, Clock::now()) * 1e9 / double(perSweep * 2000));
  }
  return best;
}

/// Coherent sweeps through one kind of accessor, kept for the whole run (warm: it has seen these
/// nodes) and new for every sweep (a grain or contact pair met for the first time).
template <class Accessor>
void coherentSpeed(const Avatar& a, const std::vector<Eigen::Vector3f>& q, double denseNs, const char* name,
                   double& sink) {
  auto warm = std::make_unique<Accessor>(a.field());  // heap: the grain accessor is 160 KB
  const double warmNs = nsPerSample([&] { return sweep(*warm, q); }, q.size(), sink);
  const double freshNs = nsPerSample([&] {
    auto fresh = std::make_unique<Accessor>(a.field());
    return sweep(*fresh, q);
  }, q.size(), sink);
  std::printf("BENCH sample_speed order=coherent vdb_ns=%.1f dense_ns=%.1f ratio=%.2f accessor=%s\n", warmNs, denseNs,
              warmNs / denseNs, name);
  std::printf("BENCH sample_speed order=coherent_fresh_accessor vdb_ns=%.1f dense_ns=%.1f ratio=%.2f accessor=%s\n",
              freshNs, denseNs, freshNs / denseNs, name);
}

void sampleSpeed() {
  const AvatarPtr a = makeSphereAvatar(23.0);
  const std::vector<Eigen::Vector3f> q = contactQueries(*a);
  DenseSampler dense{a->field().toDense()};
  double sink = 0.0;
  const double denseNs = nsPerSample([&] { return sweep(dense, q); }, q.size(), sink);
  coherentSpeed<SparseSdf::GrainAccessor>(*a, q, denseNs, "grain", sink);
  coherentSpeed<SparseSdf::Accessor>(*a, q, denseNs, "patch", sink);

  // Cache-cold: 10,000 avatars (copies of 40 shapes, own memory), one node each, random order.
  const int count = 10000;
  std::vector<AvatarPtr> built;
  for (int u = 0; u < 40; ++u) built.push_back(makeSphereAvatar(23.0 * (0.98 + 0.001 * u)));
  std::vector<std::unique_ptr<Avatar>> avatars;
  std::vector<std::unique_ptr<DenseSampler>> denses;
  for (int i = 0; i < count; ++i) {
    avatars.push_back(std::make_unique<Avatar>(*built[std::size_t(i % 40)]));
    denses.push_back(std::make_unique<DenseSampler>(DenseSampler{avatars.back()->field().toDense()}));
  }
  std::mt19937 rng(5);
  std::vector<std::pair<int, Eigen::Vector3f>> work;
  const std::vector<Eigen::Vector3f> nodes = contactQueries(*built[0]);
  for (int s = 0; s < 400000; ++s)
    work.emplace_back(int(rng() % count), nodes[rng() % nodes.size()]);
  double coldVdb = 1e9, coldDense = 1e9;
  for (int trial = 0; trial < 3; ++trial) {
    auto t0 = Clock::now();
    // A fresh accessor per sample (SparseSdf::sample): nothing cached, the worst case.
    for (const auto& w : work) {
      const PhiGrad g = avatars[std::size_t(w.first)]->field().sample(w.second.x(), w.second.y(), w.second.z());
      sink += g.phi + g.grad[0];
    }
    auto t1 = Clock::now();
    for (const auto& w : work) {
      const PhiGrad g = denses[std::size_t(w.first)]->sample(w.second.x(), w.second.y(), w.second.z());
      sink += g.phi + g.grad[0];
    }
    auto t2 = Clock::now();
    coldVdb = std::min(coldVdb, seconds(t0, t1) * 1e9 / double(work.size()));
    coldDense = std::min(coldDense, seconds(t1, t2) * 1e9 / double(work.size()));
  }
  std::printf("BENCH sample_speed order=cold vdb_ns=%.1f dense_ns=%.1f ratio=%.2f avatars=%d\n", coldVdb, coldDense,
              coldVdb / coldDense, count);
  if (sink == 42.0) std::printf("#\n");
}

void normalAccuracy() {
  const AvatarPtr a = makeSphereAvatar(23.0);
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> depth(-1.0, 0.0);
  double phiSum = 0.0, angSum = 0.0, angMax = 0.0;
  const int samples = 200000;
  for (int s = 0; s < samples; ++s) {
    const Eigen::Vector3d u = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    const double d = depth(rng);
    const Eigen::Vector3d p = (11.5 + d) * u;
    const PhiGrad g = a->sampleFrame(float(p.x()), float(p.y()), float(p.z()));
    phiSum += std::abs(g.phi - d);
    const double c = std::clamp(Eigen::Vector3d(g.grad[0], g.grad[1], g.grad[2]).normalized().dot(u), -1.0, 1.0);
    const double ang = std::acos(c) * 180.0 / M_PI;
    angSum += ang;
    angMax = std::max(angMax, ang);
  }
  std::printf("BENCH normal_accuracy diameter_vox=23 phi_mean_vox=%.4f normal_mean_deg=%.4f normal_max_deg=%.4f\n",
              phiSum / samples, angSum / samples, angMax);
}

void massProperties() {
  const AvatarPtr a = makeSphereAvatar(23.0);
  const double r = 11.5, V = 4.0 / 3.0 * M_PI * r * r * r, I = 0.4 * V * r * r;
  double inertiaErr = 0.0;
  for (int i = 0; i < 3; ++i) inertiaErr = std::max(inertiaErr, std::abs(a->massProperties().principalMoments_vox5[i] / I - 1.0));
  std::printf("BENCH mass_properties diameter_vox=23 volume_rel_err=%.2e inertia_rel_err=%.2e\n",
              std::abs(a->volume_vox3() / V - 1.0), inertiaErr);
}

}  // namespace

void runVdbSuite() {
  sampleSpeed();  // first: the memory runs leave a fragmented heap behind
  memory(23.0, 10000);
  memory(46.0, 10000);
  normalAccuracy();
  massProperties();
}

}  // namespace avatar::bench
