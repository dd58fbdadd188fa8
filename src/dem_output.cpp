#include "avatar/dem/dem_output.h"

#include "avatar/vdb/atomic_file.h"
#include "avatar/vdb/level_set_mesh.h"

#include <Eigen/Geometry>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace avatar {
namespace {

void writeText(const std::string& path, const std::function<void(std::ostream&)>& body) {
  writeTextAtomically(path, 9, body);
}

Eigen::Vector3d rotationVector(const Eigen::Quaterniond& q) {
  const Eigen::AngleAxisd aa(q);
  return aa.axis() * aa.angle();
}

}  // namespace

void TimeSeries::record(const Simulation& sim) {
  if (wallNames_.empty())
    for (std::size_t w = 0; w < sim.walls().size(); ++w)
      wallNames_.push_back(sim.walls()[w].name.empty() ? "wall" + std::to_string(w)
                                                       : sim.walls()[w].name);
  std::ostringstream row;
  row << std::setprecision(9) << sim.stepCount() << "," << sim.time_s() << ","
      << sim.kineticEnergy_J() << "," << sim.statistics().contacts << ","
      << sim.statistics().touchingPairs;
  for (std::size_t w = 0; w < sim.walls().size(); ++w) {
    const Eigen::Vector3d& f = sim.wallForce_N(w);
    row << "," << f.x() << "," << f.y() << "," << f.z() << "," << sim.wallNormalForce_N(w);
  }
  rows_.push_back(row.str());
}

void TimeSeries::write(const std::string& path) const {
  writeText(path, [&](std::ostream& out) {
    out << "step,time_s,kinetic_energy_J,contacts,touching_pairs";
    for (const std::string& n : wallNames_)
      out << "," << n << "_fx_N," << n << "_fy_N," << n << "_fz_N," << n << "_normal_N";
    out << "\n";
    for (const std::string& r : rows_) out << r << "\n";
  });
}

void GrainVtkWriter::write(const std::string& path, const Simulation& sim) {
  // Grains only: membrane spheres go to their own file (writeMembraneVtk). Grains come first,
  // so the index here is the body index.
  std::vector<Body> shown;
  for (const Body& b : sim.bodies())
    if (b.group == 0) shown.push_back(b);
  const std::vector<Body>& bodies = shown;
  std::size_t points = 0, triangles = 0;
  for (const Body& b : bodies) {
    auto it = meshes_.find(b.avatar.get());
    if (it == meshes_.end()) it = meshes_.emplace(b.avatar.get(), surfaceMesh(*b.avatar)).first;
    points += it->second.vertices.size();
    triangles += it->second.triangles.size();
  }
  writeText(path, [&](std::ostream& out) {
    out << "# vtk DataFile Version 3.0\navatar grains at step " << sim.stepCount()
        << " (t = " << sim.time_s() << " s)\nASCII\nDATASET POLYDATA\nPOINTS " << points
        << " double\n";
    for (const Body& b : bodies) {
      const Eigen::Matrix3d r = b.orientation.toRotationMatrix();
      const double voxel = b.avatar->voxelSize_m();
      for (const Eigen::Vector3d& v : meshes_.at(b.avatar.get()).vertices) {
        const Eigen::Vector3d p = b.position_m + r * (v * voxel);
        out << p.x() << " " << p.y() << " " << p.z() << "\n";
      }
    }
    out << "POLYGONS " << triangles << " " << 4 * triangles << "\n";
    std::size_t base = 0;
    for (const Body& b : bodies) {
      const TriangleMesh& m = meshes_.at(b.avatar.get());
      for (const auto& t : m.triangles)
        out << "3 " << base + t[0] << " " << base + t[1] << " " << base + t[2] << "\n";
      base += m.vertices.size();
    }
    out << "CELL_DATA " << triangles << "\nSCALARS grain_id int 1\nLOOKUP_TABLE default\n";
    for (std::size_t i = 0; i < bodies.size(); ++i)
      for (std::size_t t = 0; t < meshes_.at(bodies[i].avatar.get()).triangles.size(); ++t)
        out << i << "\n";
    auto vectors = [&](const char* name, const std::function<Eigen::Vector3d(const Body&)>& f) {
      out << "VECTORS " << name << " double\n";
      for (const Body& b : bodies) {
        const Eigen::Vector3d v = f(b);
        for (std::size_t t = 0; t < meshes_.at(b.avatar.get()).triangles.size(); ++t)
          out << v.x() << " " << v.y() << " " << v.z() << "\n";
      }
    };
    vectors("velocity_m_s", [](const Body& b) { return b.velocity_m_s; });
    vectors("angular_velocity_rad_s", [](const Body& b) { return b.angularVelocity_rad_s(); });
    vectors("rotation_vector_rad", [](const Body& b) { return rotationVector(b.orientation); });
  });
}

void writeContactsVtk(const std::string& path, const Simulation& sim) {
  const std::vector<ContactOutput> contacts = sim.contacts();
  writeText(path, [&](std::ostream& out) {
    out << "# vtk DataFile Version 3.0\navatar contacts at step " << sim.stepCount()
        << "\nASCII\nDATASET POLYDATA\nPOINTS " << 2 * contacts.size() << " double\n";
    for (const ContactOutput& c : contacts) {
      const Eigen::Vector3d a = sim.bodies()[std::size_t(c.a)].position_m;
      const Eigen::Vector3d b = c.b >= 0 ? Eigen::Vector3d(a - c.branch_m) : c.point_m;
      out << b.x() << " " << b.y() << " " << b.z() << "\n"
          << a.x() << " " << a.y() << " " << a.z() << "\n";
    }
    out << "LINES " << contacts.size() << " " << 3 * contacts.size() << "\n";
    for (std::size_t n = 0; n < contacts.size(); ++n)
      out << "2 " << 2 * n << " " << 2 * n + 1 << "\n";
    out << "CELL_DATA " << contacts.size() << "\nVECTORS force_N double\n";
    for (const ContactOutput& c : contacts)
      out << c.force_N.x() << " " << c.force_N.y() << " " << c.force_N.z() << "\n";
    out << "SCALARS normal_force_N double 1\nLOOKUP_TABLE default\n";
    for (const ContactOutput& c : contacts) out << c.force_N.dot(c.normal) << "\n";
    out << "SCALARS overlap_m double 1\nLOOKUP_TABLE default\n";
    for (const ContactOutput& c : contacts) out << c.overlap_m << "\n";
  });
}

}  // namespace avatar

namespace avatar {

std::vector<PlacedGrain> placedGrains(const Simulation& sim) {
  std::vector<PlacedGrain> out;
  for (const Body& b : sim.bodies())
    if (b.group == 0) out.push_back({b.avatar, b.position_m, b.orientation});
  return out;
}

GrainState grainState(const Simulation& sim,
                      const std::function<std::string(const Avatar*)>& idOf) {
  GrainState s;
  if (sim.periodicCell().enabled) s.periodicCell_m = sim.periodicCell().size_m;
  for (const Body& b : sim.bodies())
    s.grains.push_back({idOf(b.avatar.get()), b.position_m, b.orientation});
  return s;
}

void writeMembraneVtk(const std::string& path, const Membrane& membrane, const Simulation& sim) {
  const std::vector<Body>& bodies = sim.bodies();
  const std::size_t n = membrane.spheres();
  writeText(path, [&](std::ostream& out) {
    out << "# vtk DataFile Version 3.0\navatar membrane at step " << sim.stepCount()
        << "\nASCII\nDATASET POLYDATA\nPOINTS " << n << " double\n";
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d& p = bodies[membrane.firstBody() + i].position_m;
      out << p.x() << " " << p.y() << " " << p.z() << "\n";
    }
    const auto& triangles = membrane.triangles();
    out << "POLYGONS " << triangles.size() << " " << 4 * triangles.size() << "\n";
    for (const auto& t : triangles) out << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
    out << "POINT_DATA " << n << "\nVECTORS displacement_m double\n";
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d d =
          bodies[membrane.firstBody() + i].position_m - membrane.referencePositions_m()[i];
      out << d.x() << " " << d.y() << " " << d.z() << "\n";
    }
  });
}

void writePlatensVtk(const std::string& path, const Simulation& sim, double radius_m) {
  // Every plane wall as a disk of `radius_m` about its point (the platens' faces).
  std::vector<const Wall*> planes;
  for (const Wall& w : sim.walls())
    if (w.shape == Wall::Shape::Plane) planes.push_back(&w);
  const int sides = 48;
  writeText(path, [&](std::ostream& out) {
    out << "# vtk DataFile Version 3.0\navatar platens at step " << sim.stepCount()
        << "\nASCII\nDATASET POLYDATA\nPOINTS " << planes.size() * sides << " double\n";
    for (const Wall* w : planes) {
      const Eigen::Vector3d e1 = w->direction.unitOrthogonal(), e2 = w->direction.cross(e1);
      for (int k = 0; k < sides; ++k) {
        const double a = 2 * M_PI * k / sides;
        const Eigen::Vector3d p = w->point_m + radius_m * (std::cos(a) * e1 + std::sin(a) * e2);
        out << p.x() << " " << p.y() << " " << p.z() << "\n";
      }
    }
    out << "POLYGONS " << planes.size() << " " << planes.size() * (sides + 1) << "\n";
    for (std::size_t i = 0; i < planes.size(); ++i) {
      out << sides;
      for (int k = 0; k < sides; ++k) out << " " << i * sides + k;
      out << "\n";
    }
  });
}

}  // namespace avatar
