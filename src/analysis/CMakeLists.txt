# avatar_analysis: what the thesis's chapter 4 computes from stations of grain kinematics and
# contacts (rotations, best-fit local strain, shear bands, Christoffersen stress, fabric), the
# same for LS-DEM output and image tracking. CGAL is confined to avatar_delaunay.
add_subdirectory(delaunay)
add_library(avatar_analysis
  analysis_figures.cpp
  analysis_tables.cpp
  best_fit_strain.cpp
  contact_stress.cpp
  csv_table.cpp
  fabric.cpp
  grain_increments.cpp
  shear_band.cpp
  simulation_station.cpp
  station.cpp
  sequence_analysis.cpp
  station_pair_analysis.cpp
  triaxial_figures.cpp)
add_library(avatar::analysis ALIAS avatar_analysis)
target_link_libraries(avatar_analysis PUBLIC avatar_dem PRIVATE avatar_delaunay avatar_plot avatar_warnings)
