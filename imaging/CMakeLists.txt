# avatar_imaging: from XRCT volumes to avatars (labelled volumes today; the pipeline lands here).
add_library(avatar_imaging labels_to_avatars.cpp)
add_library(avatar::imaging ALIAS avatar_imaging)
target_link_libraries(avatar_imaging PUBLIC avatar_dem avatar_vdb PRIVATE avatar_warnings)
