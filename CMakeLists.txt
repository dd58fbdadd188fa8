cmake_minimum_required(VERSION 3.18)
project(avatar VERSION 0.1.0 LANGUAGES CXX)

# The avatar paradigm of granular mechanics: level-set avatars on OpenVDB (vdb/),
# LS-DEM (src/), LS-imaging (imaging/) and command-line front ends (apps/).
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(AVATAR_WERROR "Treat warnings as errors (CI turns this on)" OFF)
option(AVATAR_BUILD_TESTS "Build the Catch2 test suite" ON)
option(AVATAR_BUILD_BENCH "Build the benchmark programs" ON)
set(AVATAR_SANITIZE "" CACHE STRING "Sanitizer build: address, undefined or thread")

include(GNUInstallDirs)

# OpenVDB ships only a find module on Debian 12 (see ../shared/research/openvdb-facts.md).
file(GLOB _openvdb_module_dirs /usr/lib/*/cmake/OpenVDB /usr/local/lib/cmake/OpenVDB)
list(APPEND CMAKE_MODULE_PATH ${_openvdb_module_dirs})
# TBB's own config first: OpenVDB's FindTBB module then reuses TBB::tbb instead of redefining it.
find_package(TBB CONFIG REQUIRED)
find_package(OpenVDB 10 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_library(avatar_warnings INTERFACE)
target_compile_options(avatar_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
if(AVATAR_WERROR)
  target_compile_options(avatar_warnings INTERFACE -Werror)
endif()
if(AVATAR_SANITIZE)
  target_compile_options(avatar_warnings INTERFACE -fsanitize=${AVATAR_SANITIZE} -fno-omit-frame-pointer)
  target_link_options(avatar_warnings INTERFACE -fsanitize=${AVATAR_SANITIZE})
endif()

# Headers are included as <avatar/vdb/...>, <avatar/dem/...>, <avatar/imaging/...> both in the
# tree and once installed; the build tree maps those prefixes onto the source folders.
set(AVATAR_BUILD_INCLUDE ${CMAKE_BINARY_DIR}/include)
file(MAKE_DIRECTORY ${AVATAR_BUILD_INCLUDE}/avatar)
foreach(_pair "vdb;vdb" "dem;src" "imaging;imaging")
  list(GET _pair 0 _prefix)
  list(GET _pair 1 _folder)
  if(NOT EXISTS ${AVATAR_BUILD_INCLUDE}/avatar/${_prefix})
    file(CREATE_LINK ${CMAKE_SOURCE_DIR}/${_folder} ${AVATAR_BUILD_INCLUDE}/avatar/${_prefix} SYMBOLIC)
  endif()
endforeach()
configure_file(cmake/version.h.in ${AVATAR_BUILD_INCLUDE}/avatar/version.h @ONLY)

add_subdirectory(vdb)
add_subdirectory(src)
add_subdirectory(imaging)
add_subdirectory(apps)
if(AVATAR_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(AVATAR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Umbrella target and installable package: find_package(avatar) -> avatar::avatar.
add_library(avatar INTERFACE)
add_library(avatar::avatar ALIAS avatar)
target_link_libraries(avatar INTERFACE avatar_imaging avatar_diagnose avatar_analysis avatar_dem avatar_plot avatar_shape avatar_vdb)
target_include_directories(avatar INTERFACE
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

install(TARGETS avatar avatar_vdb avatar_shape avatar_dem avatar_plot avatar_analysis avatar_diagnose avatar_delaunay
  avatar_imaging avatar_warnings
  EXPORT avatarTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/avatar DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${AVATAR_BUILD_INCLUDE}/avatar/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/avatar)
install(DIRECTORY vdb/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/avatar/vdb FILES_MATCHING PATTERN "*.h")
install(DIRECTORY src/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/avatar/dem FILES_MATCHING PATTERN "*.h")
install(DIRECTORY imaging/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/avatar/imaging FILES_MATCHING PATTERN "*.h")
install(EXPORT avatarTargets NAMESPACE avatar:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/avatar)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/avatarConfig.cmake.in
  ${CMAKE_BINARY_DIR}/avatarConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/avatar)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/avatarConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/avatarConfig.cmake ${CMAKE_BINARY_DIR}/avatarConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/avatar)
