// Checkpoints: the whole dynamic state of a Simulation in a little-endian binary file. Written to a
// temporary file and renamed (a crash mid-write leaves the previous checkpoint intact); read back
// with every count and identity checked, so a checkpoint from another scene is refused by name.
#include "avatar/dem/simulation.h"

#include "avatar/vdb/atomic_file.h"

#include <cstring>
#include <fstream>
#include <type_traits>

namespace avatar {
namespace {

constexpr char kMagic[] = "AVATAR-DEM-CHECKPOINT";
constexpr uint32_t kVersion = 2;
constexpr uint64_t kEndMark = 0x454e442d43484b50ull;  // "PKHC-DNE": the last 8 bytes

class Writer {
 public:
  explicit Writer(std::ofstream& out) : out_(out) {}
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable<T>::value, "plain data only");
    out_.write(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void vec(const Eigen::Vector3d& v) { put(v.x()), put(v.y()), put(v.z()); }
  void quat(const Eigen::Quaterniond& q) { put(q.w()), put(q.x()), put(q.y()), put(q.z()); }

 private:
  std::ofstream& out_;
};

class Reader {
 public:
  Reader(std::ifstream& in, const std::string& path) : in_(in), path_(path) {}
  template <class T>
  T get(const char* field) {
    T v;
    in_.read(reinterpret_cast<char*>(&v), sizeof(T));
    if (!in_) throwFileError(path_, std::string("truncated checkpoint while reading ") + field);
    return v;
  }
  Eigen::Vector3d vec(const char* f) {
    const double x = get<double>(f), y = get<double>(f), z = get<double>(f);
    return {x, y, z};
  }
  Eigen::Quaterniond quat(const char* f) {
    const double w = get<double>(f), x = get<double>(f), y = get<double>(f), z = get<double>(f);
    return Eigen::Quaterniond(w, x, y, z);
  }
  uint64_t count(const char* field, uint64_t limit) {
    const uint64_t n = get<uint64_t>(field);
    if (n > limit)
      throwFileError(path_, std::string("implausible ") + field + " count " + std::to_string(n));
    return n;
  }
  [[noreturn]] void fail(const std::string& what) { throwFileError(path_, what); }

 private:
  std::ifstream& in_;
  const std::string& path_;
};

void writeRecords(Writer& w, const std::vector<ContactRecord>& records) {
  w.put(uint64_t(records.size()));
  for (const ContactRecord& r : records) {
    w.put(r.key);
    w.vec(r.history.shearForce_N);
    w.vec(r.point_m);
    w.vec(r.normal);
    w.vec(r.force_N);
    w.put(r.overlap_m);
  }
}

std::vector<ContactRecord> readRecords(Reader& r) {
  std::vector<ContactRecord> out(r.count("contact record", 1u << 24));
  for (ContactRecord& c : out) {
    c.key = r.get<uint32_t>("contact key");
    c.history.shearForce_N = r.vec("shear force");
    c.point_m = r.vec("contact point");
    c.normal = r.vec("contact normal");
    c.force_N = r.vec("contact force");
    c.overlap_m = r.get<double>("overlap");
  }
  return out;
}

}  // namespace

void Simulation::saveCheckpoint(const std::string& path) const {
  writeFileAtomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throwFileError(tmp, "cannot open for writing");
    Writer w(out);
    out.write(kMagic, sizeof(kMagic));
    w.put(kVersion);
    w.put(step_);
    w.put(time_s_);
    w.put(options_.timeStep_s);
    w.put(uint64_t(bodies_.size()));
    for (const Body& b : bodies_) {
      w.put(uint64_t(b.avatar->nodeCount()));
      w.put(b.avatar->volume_vox3());
      w.vec(b.position_m);
      w.quat(b.orientation);
      w.vec(b.velocity_m_s);
      w.vec(b.angularVelocityBody_rad_s);
      w.put(b.mass_kg);
      w.vec(b.inertia_kgm2);
      w.put(uint8_t(b.fixed));
    }
    w.put(uint64_t(walls_.size()));
    for (const Wall& wall : walls_) {
      w.vec(wall.point_m);
      w.vec(wall.direction);
      w.put(wall.radius_m);
      w.vec(wall.velocity_m_s);
      w.put(wall.radialVelocity_m_s);
    }
    w.put(uint8_t(cell_.enabled));
    w.vec(cell_.size_m);
    w.vec(cell_.strainRate_1_s);
    for (bool s : cell_.stressControlled) w.put(uint8_t(s));
    w.vec(cell_.targetStress_Pa);
    w.put(cell_.maxStrainRate_1_s);
    w.put(cell_.servoGain);
    w.put(uint64_t(broadPhase_.builds()));
    w.vec(broadPhase_.referenceCellSize());
    w.put(uint64_t(broadPhase_.referencePositions().size()));
    for (const Eigen::Vector3d& p : broadPhase_.referencePositions()) w.vec(p);
    w.put(uint64_t(pairs_.size()));
    for (const PairState& p : pairs_) {
      w.put(p.key.a);
      w.put(p.key.b);
      for (int8_t s : p.key.image) w.put(s);
      w.put(p.clearance_m);
      writeRecords(w, p.records);
    }
    for (const auto& list : wallContacts_) {
      w.put(uint64_t(list.size()));
      for (const WallContact& c : list) {
        w.put(c.body);
        w.put(c.clearance_m);
        writeRecords(w, c.records);
      }
    }
    w.put(kEndMark);
    out.close();
    if (!out) throwFileError(tmp, "write failed (disk full?)");
  });
}

void Simulation::loadCheckpoint(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throwFileError(path, "cannot open checkpoint");
  Reader r(in, path);
  char magic[sizeof(kMagic)];
  in.read(magic, sizeof(kMagic));
  if (!in || std::memcmp(magic, kMagic, sizeof(kMagic)) != 0)
    r.fail("not an avatar DEM checkpoint (bad magic)");
  if (r.get<uint32_t>("version") != kVersion) r.fail("unsupported checkpoint version");
  // Read everything into a copy first: a bad file leaves this simulation untouched.
  std::vector<Body> bodies = bodies_;
  const uint64_t step = r.get<uint64_t>("step");
  const double time = r.get<double>("time");
  const double dt = r.get<double>("time step");
  if (r.count("body", 1u << 30) != bodies.size())
    r.fail("body count differs from this scene (" + std::to_string(bodies.size()) + " bodies)");
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    Body& b = bodies[i];
    const uint64_t nodes = r.get<uint64_t>("node count");
    const double volume = r.get<double>("avatar volume");
    if (nodes != b.avatar->nodeCount() || volume != b.avatar->volume_vox3())
      r.fail("body " + std::to_string(i) + " has a different avatar than in this scene");
    b.position_m = r.vec("position");
    b.orientation = r.quat("orientation");
    b.velocity_m_s = r.vec("velocity");
    b.angularVelocityBody_rad_s = r.vec("angular velocity");
    b.mass_kg = r.get<double>("mass");
    b.inertia_kgm2 = r.vec("inertia");
    b.fixed = r.get<uint8_t>("fixed flag") != 0;
  }
  std::vector<Wall> walls = walls_;
  if (r.count("wall", 1u << 20) != walls.size()) r.fail("wall count differs from this scene");
  for (Wall& w : walls) {
    w.point_m = r.vec("wall point");
    w.direction = r.vec("wall direction");
    w.radius_m = r.get<double>("wall radius");
    w.velocity_m_s = r.vec("wall velocity");
    w.radialVelocity_m_s = r.get<double>("wall radial velocity");
  }
  PeriodicCell cell = cell_;
  cell.enabled = r.get<uint8_t>("cell flag") != 0;
  cell.size_m = r.vec("cell size");
  cell.strainRate_1_s = r.vec("cell strain rate");
  for (bool& s : cell.stressControlled) s = r.get<uint8_t>("cell servo flag") != 0;
  cell.targetStress_Pa = r.vec("cell target stress");
  cell.maxStrainRate_1_s = r.get<double>("cell max strain rate");
  cell.servoGain = r.get<double>("cell servo gain");
  const uint64_t builds = r.get<uint64_t>("broad-phase builds");
  const Eigen::Vector3d refCell = r.vec("broad-phase cell");
  std::vector<Eigen::Vector3d> refs(r.count("broad-phase position", 1u << 30));
  for (Eigen::Vector3d& p : refs) p = r.vec("broad-phase position");
  std::vector<PairState> pairs(r.count("pair", 1u << 30));
  for (PairState& p : pairs) {
    p.key.a = r.get<uint32_t>("pair body a");
    p.key.b = r.get<uint32_t>("pair body b");
    for (int8_t& s : p.key.image) s = r.get<int8_t>("pair image");
    if (p.key.a >= bodies.size() || p.key.b >= bodies.size())
      r.fail("pair refers to a body that does not exist");
    p.clearance_m = r.get<double>("pair clearance");
    p.records = readRecords(r);
  }
  std::vector<std::vector<WallContact>> wallContacts(walls.size());
  for (auto& list : wallContacts) {
    list.resize(r.count("wall contact", 1u << 30));
    for (WallContact& c : list) {
      c.body = r.get<uint32_t>("wall contact body");
      if (c.body >= bodies.size()) r.fail("wall contact refers to a body that does not exist");
      c.clearance_m = r.get<double>("wall contact clearance");
      c.records = readRecords(r);
    }
  }
  if (r.get<uint64_t>("end mark") != kEndMark) r.fail("corrupt checkpoint (bad end mark)");
  bodies_ = std::move(bodies);
  walls_ = std::move(walls);
  cell_ = cell;
  broadPhase_.restore(std::move(refs), refCell, builds);
  pairs_ = std::move(pairs);
  wallContacts_ = std::move(wallContacts);
  step_ = step;
  time_s_ = time;
  options_.timeStep_s = dt;
}

}  // namespace avatar
