#include "print_avatar.h"

#include <ostream>

namespace avatar::cli {

void printAvatar(std::ostream& out, const std::string& name, const Avatar& a) {
  const Eigen::Vector3d I = a.principalInertia_kgm2();
  const Eigen::Vector3d c = a.massProperties().centroid_vox;
  out << "AVATAR name=" << name << " equivalent_diameter_vox=" << a.equivalentDiameter_vox()
      << " volume_m3=" << a.volume_m3() << " mass_kg=" << a.mass_kg() << " inertia_kgm2=" << I.x()
      << "," << I.y() << "," << I.z() << " centroid_vox=" << c.x() << "," << c.y() << "," << c.z()
      << " bounding_radius_m=" << a.boundingRadius_m() << " nodes=" << a.nodeCount()
      << " voxel_size_m=" << a.voxelSize_m() << " density_kg_m3=" << a.material().density_kg_m3
      << " bytes=" << a.memoryBytes() << "\n";
}

}  // namespace avatar::cli
