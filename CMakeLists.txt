cmake_minimum_required(VERSION 3.25)
project(ibr VERSION 0.1.0 LANGUAGES CXX)

# ibr: image-based scene editing toolchain. Layers, each a static library that depends only
# on the ones before it (lib/CMakeLists.txt lists them); tools in tools/ are thin mains over
# these libraries. The design: docs/design.md.

set(CMAKE_CXX_STANDARD 23)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-Wall -Wextra -Wshadow)
# CI builds with -DIBR_WERROR=ON (scripts/build reads IBR_WERROR=1 from the environment).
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
# find_package(OpenImageIO CONFIG) breaks the generate step on Debian 12 (see docs/design.md §10).
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)  # the ibr_oiio plugin only
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
# OpenGL: headers only. lib/gl loads libOSMesa or libEGL with dlopen when the first context
# is made (gl/context.hpp), so no binary links a GL library; a backend whose headers are
# missing is not built.
include(CheckIncludeFileCXX)
check_include_file_cxx(GL/glcorearb.h IBR_HAVE_GLCOREARB_H)
check_include_file_cxx(GL/glext.h IBR_HAVE_GLEXT_H)
check_include_file_cxx(GL/osmesa.h IBR_HAVE_OSMESA_H)
check_include_file_cxx(EGL/egl.h IBR_HAVE_EGL_H)
if(NOT IBR_HAVE_GLCOREARB_H AND NOT IBR_HAVE_GLEXT_H)
  message(FATAL_ERROR "OpenGL headers not found (GL/glcorearb.h or GL/glext.h: libgl-dev)")
endif()
set(ibr_gl_backends)
if(IBR_HAVE_OSMESA_H)
  list(APPEND ibr_gl_backends osmesa)
endif()
if(IBR_HAVE_EGL_H)
  list(APPEND ibr_gl_backends egl)
endif()
if(NOT ibr_gl_backends)
  message(FATAL_ERROR "no OpenGL backend: neither GL/osmesa.h (libosmesa6-dev) nor EGL/egl.h "
                      "(libegl-dev) found")
endif()
message(STATUS "OpenGL backends built: ${ibr_gl_backends}")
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
include(cmake/version.cmake)
include(cmake/install.cmake)  # cmake --install build --prefix DIR (README "Install and build")

include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
  add_subdirectory(bench)  # uses the test scenes
  add_subdirectory(fuzz)   # replays of the fuzz corpora (fuzz.*.replay)
endif()
