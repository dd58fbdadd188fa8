# avatar_dem: the LS-DEM layer (bodies placed in the world; the contact engine lands here).
add_library(avatar_dem scene.cpp)
add_library(avatar::dem ALIAS avatar_dem)
target_link_libraries(avatar_dem PUBLIC avatar_vdb PRIVATE avatar_warnings)
