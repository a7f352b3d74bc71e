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
# Address + undefined-behaviour sanitizers (g++), for scripts/test-sanitize (build-asan/): every
# library, tool and test is instrumented; an undefined-behaviour report aborts the program.
option(IBR_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(IBR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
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

# libFuzzer targets with AddressSanitizer and UndefinedBehaviorSanitizer (clang), for
# scripts/fuzz (build-fuzz/): the libraries they need and the targets only (fuzz/CMakeLists.txt).
option(IBR_FUZZ "Build the libFuzzer targets in fuzz/ (clang only) instead of the tree" OFF)
if(IBR_FUZZ)
  enable_testing()  # fuzz.*.short (ctest -L fuzz)
  add_subdirectory(fuzz)
  return()
endif()

add_subdirectory(lib)
add_subdirectory(tools)

include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
  add_subdirectory(bench)  # uses the test scenes
  add_subdirectory(fuzz)   # replays of the fuzz corpora (fuzz.*.replay)
endif()
