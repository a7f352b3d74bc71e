cmake_minimum_required(VERSION 3.25)
project(ibr VERSION 0.1.0 LANGUAGES CXX)

# ibr: image-based scene editing toolchain. Layers, each a static library that depends only
# on the ones before it (COLMAP-style):
#   ibr_core   (errors, JSON, images, files)  ->  ibr_camera (camera forms, matrices)
#   ->  ibr_warp (McMillan-Bishop warping)    ->  ibr_scene  (manifests, importers)
# Tools in tools/ are thin mains over these libraries.

set(CMAKE_CXX_STANDARD 23)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-Wall -Wextra)
option(IBR_WERROR "Treat warnings as errors" OFF)
if(IBR_WERROR)
  add_compile_options(-Werror)
endif()

find_package(PkgConfig REQUIRED)
# find_package(OpenImageIO CONFIG) breaks the generate step on Debian 12 (see DESIGN §10).
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(OpenEXR REQUIRED)
find_package(glm REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(lib)
add_subdirectory(tools)

include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
  add_subdirectory(bench)  # uses the test scenes
endif()
