# Catch2 v2 suite, mirroring the source tree; tags: [vdb] [dem] [imaging] [analysis] [plot] [diagnose] [tools] [slow]
# [data].
find_package(Catch2 2 REQUIRED)
find_package(ZLIB REQUIRED)  # the PNG test decodes what it wrote
include(Catch)
add_executable(avatar_tests
  test_main.cpp
  vdb/test_sparse_sdf.cpp
  vdb/test_sampling.cpp
  vdb/test_inside_extent.cpp
  vdb/test_mass_properties.cpp
  vdb/test_nodes.cpp
  vdb/test_avatar_io.cpp
  vdb/test_morphology.cpp
  vdb/test_mesh.cpp
  vdb/shape/test_sand_grains.cpp
  dem/test_scene.cpp
  dem/test_cluster_transform.cpp
  dem/test_contact.cpp
  dem/test_deposition.cpp
  dem/test_dynamics.cpp
  dem/test_invariance.cpp
  dem/test_output.cpp
  dem/test_periodic.cpp
  dem/test_periodic_packing.cpp
  dem/test_rigid_triaxial.cpp
  dem/test_membrane.cpp
  dem/test_membrane_triaxial.cpp
  dem/test_periodic_triaxial.cpp
  imaging/test_labels.cpp
  imaging/test_volume_io.cpp
  imaging/test_synthetic_scan.cpp
  imaging/test_segmentation.cpp
  imaging/test_scan_to_avatars.cpp
  imaging/test_tracking_contacts.cpp
  imaging/test_neck_fit.cpp
  imaging/test_cubic_interpolation.cpp
  analysis/test_kinematics.cpp
  analysis/test_shear_band.cpp
  analysis/test_contact_stress.cpp
  analysis/test_fabric.cpp
  analysis/test_station_io.cpp
  analysis/test_sequence_output.cpp
  plot/test_plot.cpp
  diagnose/test_curve_features.cpp
  diagnose/test_measured_test.cpp
  diagnose/test_bayesian_optimiser.cpp
  diagnose/test_mechanisms.cpp
  diagnose/test_observations.cpp
  diagnose/test_diagnosis.cpp
  diagnose/test_dem_simulator_state.cpp
  diagnose/test_grain_library.cpp)
target_link_libraries(avatar_tests PRIVATE avatar_imaging avatar_diagnose avatar_analysis avatar_plot avatar_dem avatar_shape avatar_vdb Catch2::Catch2 ZLIB::ZLIB avatar_warnings)
target_compile_definitions(avatar_tests PRIVATE
  AVATAR_DEFAULT_MEASURED_DATA="${CMAKE_SOURCE_DIR}/../shared/data/measured")
catch_discover_tests(avatar_tests)
add_test(NAME cli_errors COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/apps/cli_errors.sh $<TARGET_FILE:avatar_cli>)
add_test(NAME downstream_find_package
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/downstream/run.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(downstream_find_package PROPERTIES RUN_SERIAL TRUE)
