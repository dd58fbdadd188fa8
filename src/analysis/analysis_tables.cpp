#include "avatar/dem/analysis/analysis_tables.h"

#include "avatar/vdb/atomic_file.h"

#include <cmath>
#include <functional>

namespace avatar {
namespace {

void writeSymmetric(std::ostream& out, const Eigen::Matrix3d& m) {
  out << ',' << m(0, 0) << ',' << m(1, 1) << ',' << m(2, 2) << ',' << m(1, 2) << ',' << m(0, 2)
      << ',' << m(0, 1);
}

}  // namespace

void writeGrainTable(const std::string& path, const PairAnalysis& a,
                     const std::vector<double>& cumulativeRotation_rad) {
  writeTextAtomically(path, 10, [&](std::ostream& out) {
    out << "id,x_m,y_m,z_m,ux_m,uy_m,uz_m,rotx_rad,roty_rad,rotz_rad,rotation_rad,"
           "cumulative_rotation_rad,exx,eyy,ezz,eyz,exz,exy,eps_v,eps_s,strain_valid,on_hull,"
           "strain_outlier,rotation_outlier,distance_from_band_m\n";
    for (std::size_t i = 0; i < a.increments.grains.size(); ++i) {
      const GrainIncrement& g = a.increments.grains[i];
      out << g.id;
      for (const Eigen::Vector3d* v : {&g.position_m, &g.displacement_m, &g.rotation_rad})
        out << ',' << v->x() << ',' << v->y() << ',' << v->z();
      out << ',' << g.rotationAngle_rad << ',' << cumulativeRotation_rad[i];
      writeSymmetric(out, g.strain);
      out << ',' << g.strain.trace() << ',' << g.deviatoricStrain << ',' << g.strainValid << ','
          << g.onHull << ',' << a.strainOutlier[i] << ',' << a.rotationOutlier[i] << ','
          << a.distanceFromBand_m[i] << '\n';
    }
  });
}

void writeGrainVtk(const std::string& path, const PairAnalysis& a,
                   const std::vector<double>& cumulativeRotation_rad) {
  const std::vector<GrainIncrement>& g = a.increments.grains;
  writeTextAtomically(path, 10, [&](std::ostream& out) {
    out << "# vtk DataFile Version 3.0\navatar analysis: grain increments\nASCII\n"
           "DATASET POLYDATA\nPOINTS "
        << g.size() << " double\n";
    for (const GrainIncrement& k : g)
      out << k.position_m.x() << ' ' << k.position_m.y() << ' ' << k.position_m.z() << '\n';
    out << "VERTICES " << g.size() << ' ' << 2 * g.size() << '\n';
    for (std::size_t i = 0; i < g.size(); ++i) out << "1 " << i << '\n';
    out << "POINT_DATA " << g.size() << '\n';
    auto scalars = [&](const char* name, const std::function<double(std::size_t)>& value) {
      out << "SCALARS " << name << " double 1\nLOOKUP_TABLE default\n";
      for (std::size_t i = 0; i < g.size(); ++i) {
        const double v = value(i);
        out << (std::isfinite(v) ? v : 0.0) << '\n';  // VTK readers choke on "nan"
      }
    };
    auto vectors = [&](const char* name, const std::function<Eigen::Vector3d(std::size_t)>& value) {
      out << "VECTORS " << name << " double\n";
      for (std::size_t i = 0; i < g.size(); ++i) {
        const Eigen::Vector3d v = value(i);
        out << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
      }
    };
    scalars("id", [&](std::size_t i) { return static_cast<double>(g[i].id); });
    vectors("displacement_m", [&](std::size_t i) { return g[i].displacement_m; });
    vectors("rotation_rad", [&](std::size_t i) { return g[i].rotation_rad; });
    scalars("rotation_rad", [&](std::size_t i) { return g[i].rotationAngle_rad; });
    scalars("cumulative_rotation_rad", [&](std::size_t i) { return cumulativeRotation_rad[i]; });
    scalars("eps_s", [&](std::size_t i) { return g[i].deviatoricStrain; });
    scalars("eps_v", [&](std::size_t i) { return g[i].strainValid ? g[i].strain.trace() : 0.0; });
    scalars("strain_outlier", [&](std::size_t i) { return a.strainOutlier[i] ? 1.0 : 0.0; });
    scalars("rotation_outlier", [&](std::size_t i) { return a.rotationOutlier[i] ? 1.0 : 0.0; });
    scalars("distance_from_band_m", [&](std::size_t i) { return a.distanceFromBand_m[i]; });
  });
}

void writeProfileTable(const std::string& path, const PairAnalysis& a) {
  writeTextAtomically(path, 10, [&](std::ostream& out) {
    out << "distance_m,distance_d50,grains,mean_eps_s,mean_rotation_rad\n";
    for (std::size_t b = 0; b < a.profile.distance_m.size(); ++b)
      out << a.profile.distance_m[b] << ',' << a.profile.distance_m[b] / a.grainDiameter_m << ','
          << a.profile.grains[b] << ',' << a.profile.meanStrain[b] << ','
          << a.profile.meanRotation_rad[b] << '\n';
  });
}

void writeStressTable(const std::string& path, const PairAnalysis& a) {
  writeTextAtomically(path, 10, [&](std::ostream& out) {
    out << "region,volume_m3,contacts,sxx_Pa,syy_Pa,szz_Pa,syz_Pa,sxz_Pa,sxy_Pa,sigma1_Pa,"
           "sigma2_Pa,sigma3_Pa,sigma1_x,sigma1_y,sigma1_z,sigma1_inclination_deg,mobilised_"
           "friction_deg,fxx,fyy,fzz,fyz,fxz,"
           "fxy,anisotropy\n";
    const std::pair<const char*, const RegionStress*> regions[] = {
        {"specimen", &a.specimen}, {"band", &a.band}, {"outside", &a.outside}};
    for (const auto& [name, r] : regions) {
      if (!(r->volume_m3 > 0)) continue;
      out << name << ',' << r->volume_m3 << ',' << r->contacts;
      writeSymmetric(out, 0.5 * (r->stress_Pa + r->stress_Pa.transpose()));
      out << ',' << r->principal.values_Pa(0) << ',' << r->principal.values_Pa(1) << ','
          << r->principal.values_Pa(2) << ',' << r->principal.directions(0, 0) << ','
          << r->principal.directions(1, 0) << ',' << r->principal.directions(2, 0) << ','
          << r->principal.sigma1Inclination_deg << ',' << r->principal.mobilisedFriction_deg;
      writeSymmetric(out, r->fabric);
      out << ',' << r->anisotropy << '\n';
    }
  });
}

void writeRoseTable(const std::string& path, const PairAnalysis& a,
                    const EqualAreaHemisphere& bins) {
  writeTextAtomically(path, 10, [&](std::ostream& out) {
    out << "bin,cx,cy,cz,area_sr";
    for (const char* region : {"specimen", "band", "outside"})
      out << ',' << region << "_contacts," << region << "_contacts_per_m3," << region
          << "_force_N_per_m3";
    out << '\n';
    for (int b = 0; b < bins.bins(); ++b) {
      const Eigen::Vector3d c = bins.centre(b);
      out << b << ',' << c.x() << ',' << c.y() << ',' << c.z() << ',' << bins.binArea_sr();
      for (const RegionStress* r : {&a.specimen, &a.band, &a.outside}) {
        if (r->rose.contacts.empty()) {
          out << ",0,0,0";
          continue;
        }
        out << ',' << r->rose.contacts[b] << ',' << r->rose.contactsPerVolume(b) << ','
            << r->rose.forcePerVolume_N_m3(b);
      }
      out << '\n';
    }
  });
}

}  // namespace avatar
