# avatar_imaging: from XRCT volumes to avatars (LS-imaging): volume files, synthetic scans,
# filters, Otsu, distance transform, watershed, per-grain level sets, tracking, image contacts.
find_package(TIFF REQUIRED)
add_library(avatar_imaging
  volume.cpp
  volume_io.cpp
  image_filters.cpp
  synthetic_scan.cpp
  otsu_threshold.cpp
  distance_transform.cpp
  watershed.cpp
  grain_intensity.cpp
  contact_splits.cpp
  neck_fit.cpp
  grain_level_set.cpp
  edge_profile.cpp
  cubic_interpolation.cpp
  scan_to_avatars.cpp
  grain_tracking.cpp
  image_contacts.cpp
  accuracy_trials.cpp
  labels_to_avatars.cpp)
add_library(avatar::imaging ALIAS avatar_imaging)
target_link_libraries(avatar_imaging PUBLIC avatar_dem avatar_shape avatar_vdb PRIVATE TIFF::TIFF avatar_warnings)
