# avatar_plot: PNG figures (line charts, maps, rose diagrams) without any plotting dependency.
find_package(ZLIB REQUIRED)
add_library(avatar_plot png_writer.cpp raster.cpp colormap.cpp charts.cpp)
add_library(avatar::plot ALIAS avatar_plot)
target_link_libraries(avatar_plot PUBLIC avatar_vdb PRIVATE ZLIB::ZLIB avatar_warnings)
