// Fabric: spherical histograms ("rose diagrams", Kanatani 1984) of contact normals and of contact
// forces on equal-area bins, normalised per unit volume so that a band and the rest of the
// specimen compare; and the fabric tensor F = <n (x) n> with its deviatoric anisotropy.
// Contact normals are axial (n and -n are the same contact), so the bins cover the upper
// hemisphere (z >= 0) and a direction is folded onto it before binning.
#pragma once

#include "avatar/dem/analysis/station.h"

#include <Eigen/Core>

#include <functional>
#include <vector>

namespace avatar {

/// An exactly equal-area partition of the upper hemisphere (a polar cap plus collars of equal
/// sectors whose boundaries are placed so every region has area 2 pi / bins; the recursive zonal
/// construction of Leopardi 2006, one level). Written here because OpenVDB, Eigen and CGAL have
/// no spherical partition.
class EqualAreaHemisphere {
 public:
  explicit EqualAreaHemisphere(int bins);
  int bins() const { return bins_; }
  /// The bin of direction `d` (any length > 0; folded to z >= 0).
  int binOf(const Eigen::Vector3d& d) const;
  /// Unit direction at the middle of a bin.
  Eigen::Vector3d centre(int bin) const;
  double binArea_sr() const;
  /// Collars from the pole: each with its z range and number of sectors (the cap is collar 0).
  struct Collar {
    double zTop, zBottom;
    int sectors, firstBin;
  };
  const std::vector<Collar>& collars() const { return collars_; }

 private:
  int bins_;
  std::vector<Collar> collars_;
};

struct RoseDiagram {
  std::vector<double> contacts;  ///< per bin: contacts with their normal in the bin
  std::vector<double> force_N;   ///< per bin: sum of |F| of the forces pointing into the bin
  std::size_t total = 0;         ///< contacts binned (= the sum of `contacts`)
  double volume_m3 = 0.0;        ///< the volume the contacts were taken from
  double contactsPerVolume(int bin) const { return contacts[bin] / volume_m3; }
  double forcePerVolume_N_m3(int bin) const { return force_N[bin] / volume_m3; }
};

RoseDiagram roseDiagram(const EqualAreaHemisphere& bins,
                        const std::vector<StationContact>& contacts, double volume_m3,
                        const std::function<bool(const StationContact&)>& select = {});

/// F = (1/N) sum n (x) n over the selected contacts (zero when none).
Eigen::Matrix3d fabricTensor(const std::vector<StationContact>& contacts,
                             const std::function<bool(const StationContact&)>& select = {});
/// a = sqrt(3/2 a':a') with a' = 15/2 (F - I/3): the deviatoric coefficient of the density
/// E(n) = (1 + a'_ij n_i n_j) / 4 pi (Rothenburg and Bathurst 1989, 3-D); 0 when isotropic.
double fabricAnisotropy(const Eigen::Matrix3d& fabric);

/// A planar rose for figures: the directions `d` projected on the plane (e1, e2), binned by
/// angle over [0, 2 pi) counter-clockwise from e1 in `sectors`, each weight split between the
/// direction and its opposite (axial data).
std::vector<double> planarRose(const std::vector<Eigen::Vector3d>& d,
                               const std::vector<double>& weight, const Eigen::Vector3d& e1,
                               const Eigen::Vector3d& e2, int sectors);

}  // namespace avatar
