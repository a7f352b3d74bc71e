# What `cmake --install build --prefix DIR` puts where (README "Install and build"):
#   DIR/bin/ibr-*                     the tools
#   DIR/lib/ibr/ibr_oiio.so           the OpenImageIO plugin, where the tools look for it
#                                     (<exe dir>/../lib/ibr/, lib/core/image_plugin.hpp)
#   DIR/share/man/man1/ibr-*.1        the man pages
#   DIR/share/doc/ibr/                README.md and docs/ (as in the tree: its links hold)
#   DIR/include/ibr/<layer>/*.hpp     the library headers (-I DIR/include/ibr), and
#   DIR/include/ibr/version.hpp       the version header (-I DIR/include, "ibr/version.hpp")
#   DIR/<libdir>/libibr_*.a           the static libraries, with
#   DIR/<libdir>/cmake/ibr/           the CMake package (find_package(ibr): ibr::ibr, ibr::core...)
#   DIR/<libdir>/pkgconfig/ibr.pc     the same for pkg-config
# Included after lib/ and tools/ are added; the targets are found in those folders, so a tool
# or library added there is installed without a change here.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# ibr_targets_of(OUT TYPE DIR): the targets of TYPE (EXECUTABLE, STATIC_LIBRARY) defined in
# DIR or below, in definition order.
function(ibr_targets_of out type dir)
  set(found)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t IN LISTS targets)
    get_target_property(t_type ${t} TYPE)
    if(t_type STREQUAL type)
      list(APPEND found ${t})
    endif()
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(sub IN LISTS subdirs)
    ibr_targets_of(sub_found ${type} ${sub})
    list(APPEND found ${sub_found})
  endforeach()
  set(${out} ${found} PARENT_SCOPE)
endfunction()

ibr_targets_of(ibr_tools EXECUTABLE ${PROJECT_SOURCE_DIR}/tools)
install(TARGETS ${ibr_tools} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ibr_oiio LIBRARY DESTINATION lib/ibr)  # fixed: the tools look in ../lib/ibr
file(GLOB ibr_man_pages ${PROJECT_SOURCE_DIR}/man/*.1)
install(FILES ${ibr_man_pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs DESTINATION ${CMAKE_INSTALL_DOCDIR})  # README.md links docs/

# The libraries: every static ibr_* library as ibr::<layer>, and ibr::ibr for all of them.
ibr_targets_of(ibr_libs STATIC_LIBRARY ${PROJECT_SOURCE_DIR}/lib)
list(FILTER ibr_libs INCLUDE REGEX "^ibr_")
foreach(lib IN LISTS ibr_libs)
  string(REGEX REPLACE "^ibr_" "" short ${lib})
  set_target_properties(${lib} PROPERTIES EXPORT_NAME ${short})
endforeach()
target_include_directories(
  ibr_core PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/ibr>
                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
add_library(ibr_all INTERFACE)
target_link_libraries(ibr_all INTERFACE ${ibr_libs})
set_target_properties(ibr_all PROPERTIES EXPORT_NAME ibr)
install(TARGETS ${ibr_libs} ibr_all EXPORT ibrTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/lib/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ibr
        FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h")
install(FILES ${PROJECT_BINARY_DIR}/generated/ibr/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ibr)
set(ibr_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/ibr)
install(EXPORT ibrTargets NAMESPACE ibr:: DESTINATION ${ibr_cmake_dir})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/ibrConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/ibrConfig.cmake
                              INSTALL_DESTINATION ${ibr_cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ibrConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ibrConfig.cmake ${PROJECT_BINARY_DIR}/ibrConfigVersion.cmake
        DESTINATION ${ibr_cmake_dir})

# ibr.pc: the libraries, users first (static linking order), then what they need.
set(IBR_PC_LIBS)
foreach(lib edit synth pipeline render state scene gl warp camera raster core)
  if(TARGET ibr_${lib})
    string(APPEND IBR_PC_LIBS " -libr_${lib}")
  endif()
endforeach()
string(STRIP "${IBR_PC_LIBS}" IBR_PC_LIBS)
set(CMAKE_DL_LIBS_FLAG)
if(CMAKE_DL_LIBS)
  set(CMAKE_DL_LIBS_FLAG -l${CMAKE_DL_LIBS})
endif()
# Libraries built with the sanitizers (IBR_SANITIZE) need their runtimes in every program that
# links them: the installed package and ibr.pc say so.
if(IBR_SANITIZE)
  target_link_options(ibr_core INTERFACE $<INSTALL_INTERFACE:-fsanitize=address,undefined>)
  string(APPEND CMAKE_DL_LIBS_FLAG " -fsanitize=address,undefined")
endif()
# The prefix is the one `cmake --install --prefix` is given: ibr.pc is written at install time.
install(CODE "
  set(CMAKE_INSTALL_LIBDIR \"${CMAKE_INSTALL_LIBDIR}\")
  set(CMAKE_INSTALL_INCLUDEDIR \"${CMAKE_INSTALL_INCLUDEDIR}\")
  set(PROJECT_VERSION \"${PROJECT_VERSION}\")
  set(IBR_PC_LIBS \"${IBR_PC_LIBS}\")
  set(CMAKE_DL_LIBS_FLAG \"${CMAKE_DL_LIBS_FLAG}\")
  configure_file(\"${CMAKE_CURRENT_LIST_DIR}/ibr.pc.in\"
                 \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/pkgconfig/ibr.pc\" @ONLY)
  message(STATUS \"Installing: \$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/pkgconfig/ibr.pc\")
")
