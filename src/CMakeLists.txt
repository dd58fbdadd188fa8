# avatar_dem: the LS-DEM layer: bodies, contact laws, node-to-surface contact, walls, periodic
# cell, integration, checkpoints, output.
add_library(avatar_dem
  body.cpp
  box_deposition.cpp
  broad_phase.cpp
  checkpoint.cpp
  cluster_transform.cpp
  contact_law_registry.cpp
  contact_laws.cpp
  contact_side.cpp
  membrane.cpp
  membrane_triaxial.cpp
  dem_output.cpp
  narrow_phase.cpp
  periodic_packing.cpp
  rigid_body_motion.cpp
  rigid_triaxial.cpp
  scene.cpp
  specimen_folder.cpp
  simulation.cpp
  state_io.cpp
  triaxial_checkpoint.cpp
  triaxial_config.cpp
  triaxial_run.cpp
  step_benchmark.cpp
  periodic_triaxial.cpp
  tilting_platen.cpp
  wall.cpp)
add_library(avatar::dem ALIAS avatar_dem)
target_link_libraries(avatar_dem PUBLIC avatar_vdb TBB::tbb PRIVATE avatar_warnings)

add_subdirectory(plot)
add_subdirectory(analysis)
add_subdirectory(diagnose)
