# Fuzz targets: one LLVMFuzzerTestOneInput per parser of user input (fuzz/<target>.cpp; docs/testing.md,
# "Fuzzing"). Included twice over:
#  - the normal build (build/, any compiler): each target linked with replay_main.cpp as
#    fuzz_<target>_replay, and the ctest fuzz.<target>.replay feeding it every file of
#    fuzz/corpus/<target> and fuzz/regressions/<target>, so every test run replays both;
#  - -DIBR_FUZZ=ON (build-fuzz/, clang only; scripts/fuzz): from the top-level CMakeLists.txt
#    instead of lib/, tools/ and tests/. The libraries the targets need are compiled with
#    -fsanitize=fuzzer-no-link,address,undefined, the targets linked with
#    -fsanitize=fuzzer,address,undefined (libFuzzer's main), and the ctest fuzz.<target>.short
#    runs each for 3 s from its corpus and regressions (label fuzz: ctest -L fuzz).
set(IBR_FUZZ_TARGETS
    scene_manifest camera state mask paint paint_ops syntax transforms colmap list colmap_depth)
set(IBR_FUZZ_RASTER_TARGETS paint_ops syntax)  # the others need ibr_state only

if(NOT IBR_FUZZ)
  add_library(ibr_fuzz_replay_main OBJECT replay_main.cpp)  # compiled once for all targets
  foreach(t IN LISTS IBR_FUZZ_TARGETS)
    add_executable(fuzz_${t}_replay ${t}.cpp $<TARGET_OBJECTS:ibr_fuzz_replay_main>)
    target_include_directories(fuzz_${t}_replay PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    if(t IN_LIST IBR_FUZZ_RASTER_TARGETS)
      target_link_libraries(fuzz_${t}_replay PRIVATE ibr_raster)
    else()
      target_link_libraries(fuzz_${t}_replay PRIVATE ibr_state)
    endif()
    add_test(NAME fuzz.${t}.replay
             COMMAND fuzz_${t}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t}
                     ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
    set_tests_properties(fuzz.${t}.replay PROPERTIES TIMEOUT 600 LABELS fuzz)
  endforeach()
  return()
endif()

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "IBR_FUZZ needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}: "
                      "configure with -DCMAKE_CXX_COMPILER=clang++-19 (scripts/fuzz does)")
endif()
# An undefined-behaviour report aborts (a crash to libFuzzer); line tables for the reports.
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                    -fno-omit-frame-pointer -gline-tables-only)
add_link_options(-fsanitize=address,undefined)
# Only the libraries the targets link are built (EXCLUDE_FROM_ALL).
add_subdirectory(${PROJECT_SOURCE_DIR}/lib ${CMAKE_BINARY_DIR}/lib EXCLUDE_FROM_ALL)

find_program(IBR_BASH bash REQUIRED)
foreach(t IN LISTS IBR_FUZZ_TARGETS)
  add_executable(fuzz_${t} ${t}.cpp)
  target_include_directories(fuzz_${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  if(t IN_LIST IBR_FUZZ_RASTER_TARGETS)
    target_link_libraries(fuzz_${t} PRIVATE ibr_raster)
  else()
    target_link_libraries(fuzz_${t} PRIVATE ibr_state)
  endif()
  add_test(NAME fuzz.${t}.short
           COMMAND ${IBR_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/run-fuzzer.sh $<TARGET_FILE:fuzz_${t}>
                   ${t} 3 ${CMAKE_BINARY_DIR}/fuzz-work)
  set_tests_properties(fuzz.${t}.short PROPERTIES TIMEOUT 600 LABELS fuzz)
endforeach()
