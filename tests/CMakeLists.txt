# Test support: the analytic scene (closed-form geometry) and its writer.
add_library(ibr_testdata STATIC support/analytic.cpp support/scratch.cpp)
target_include_directories(ibr_testdata PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ibr_testdata PUBLIC ibr_scene)

# Ground-truth evaluation shared by the tests and the benchmarks.
add_library(ibr_evaluate STATIC support/skin_score.cpp support/region_score.cpp)
target_include_directories(ibr_evaluate PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ibr_evaluate PUBLIC ibr_pipeline ibr_synth)

add_executable(make-analytic-scene support/make_analytic_scene.cpp)
target_link_libraries(make-analytic-scene PRIVATE ibr_testdata)
add_executable(image-psnr support/image_psnr.cpp)
target_link_libraries(image-psnr PRIVATE ibr_core)

# Unit tests: one GoogleTest binary per library module, named after it, run as one ctest
# test (unit.<module>: one process, so a binary's set-up, such as a GL context or a scene on
# disk, is made once for all its cases; --gtest_filter selects cases when run by hand).
# ibr_unit_test(NAME LIBS...)
function(ibr_unit_test name)
  add_executable(${name} unit/${name}.cpp)
  target_link_libraries(${name} PRIVATE ibr_testdata ${ARGN} GTest::gtest_main)
  # The code under test is in lib/ (-O3); the test's own code is assertions: -O1 builds faster.
  target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O1>)
  string(REPLACE "test_" "" module ${name})
  add_test(NAME unit.${module} COMMAND ${name} --gtest_brief=1
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  # Generous: a limit catches a hang, never a slow (loaded, sanitized) machine.
  set_tests_properties(unit.${module} PROPERTIES TIMEOUT 900 LABELS unit)
endfunction()
foreach(t test_json_io test_file_io test_image test_camera test_camera_path test_warp test_scene test_pack
         test_depth_fusion
         test_importers)
  ibr_unit_test(${t})
endforeach()
ibr_unit_test(test_synth ibr_synth)
foreach(t test_render test_normals)
  ibr_unit_test(${t} ibr_render)
endforeach()
ibr_unit_test(test_state ibr_pipeline)
ibr_unit_test(test_edit ibr_edit ibr_evaluate)
ibr_unit_test(test_cut_captured ibr_edit ibr_synth)
# The dining room with its object ids (tests of ibr-cut --whole and ibr-fill).
add_library(ibr_room STATIC support/room.cpp)
target_include_directories(ibr_room PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ibr_room PUBLIC ibr_edit ibr_synth GTest::gtest)
ibr_unit_test(test_cut_whole ibr_room)
ibr_unit_test(test_fill ibr_room ibr_evaluate)
ibr_unit_test(test_paint_canvas ibr_raster)
ibr_unit_test(test_raster ibr_raster)
ibr_unit_test(test_tool_ops ibr_edit)
ibr_unit_test(test_parsers ibr_edit)
ibr_unit_test(test_rim_depth ibr_edit)
ibr_unit_test(test_inpaint ibr_edit)
foreach(t test_import test_paint)
  ibr_unit_test(${t} ibr_edit ibr_synth)
endforeach()
ibr_unit_test(test_synth_render ibr_pipeline ibr_synth)
ibr_unit_test(test_select ibr_edit ibr_synth)
ibr_unit_test(test_export ibr_edit ibr_synth)
# The OpenGL backends (OSMesa, EGL): contexts, readback, nesting, the same render bytes.
ibr_unit_test(test_gl ibr_render)
target_link_libraries(test_gl PRIVATE ibr_tool)  # tools/common/tool.hpp's gl_backend_of

# End-to-end tests of the real executables.
include(cli/CMakeLists.txt)

# Sanitized builds only: the sanitizers are live and a report fails a test (sanitize.canary.*:
# one deliberate fault per sanitizer), and every tool carries the AddressSanitizer runtime.
if(IBR_SANITIZE AND IBR_BASH)
  add_executable(canary sanitize/canary.cpp)
  # UBSan's object-size check would report the heap overflow before AddressSanitizer does.
  target_compile_options(canary PRIVATE -fno-sanitize=object-size)
  set(ibr_canary_cases
      "heap-overflow|AddressSanitizer: heap-buffer-overflow"
      "use-after-free|AddressSanitizer: heap-use-after-free"
      "signed-overflow|runtime error: signed integer overflow"
      "leak|LeakSanitizer: detected memory leaks"
      "clean|none")
  foreach(c IN LISTS ibr_canary_cases)
    string(REPLACE "|" ";" c "${c}")
    list(GET c 0 mode)
    list(GET c 1 report)
    string(REPLACE "-" "_" name ${mode})
    add_test(NAME sanitize.canary.${name}
             COMMAND ${IBR_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/sanitize/check-sanitizers.sh
                     $<TARGET_FILE:canary> ${mode} "${report}")
    set_tests_properties(sanitize.canary.${name} PROPERTIES TIMEOUT 60 LABELS sanitize)
  endforeach()
  set(ibr_tool_files)
  foreach(tool ibr-scene ibr-info ibr-render ibr-synth ibr-cut ibr-paste ibr-layer ibr-skin
               ibr-view ibr-import ibr-paint ibr-relight ibr-fill ibr-export)
    list(APPEND ibr_tool_files $<TARGET_FILE:${tool}>)
  endforeach()
  add_test(NAME sanitize.tools
           COMMAND ${IBR_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/sanitize/check-sanitizers.sh --tools
                   ${ibr_tool_files})
  set_tests_properties(sanitize.tools PROPERTIES TIMEOUT 60 LABELS sanitize)
endif()

# Sanitized builds (IBR_SANITIZE, scripts/test-sanitize) run 2-4x slower: every test gets 4x
# its time limit (the GoogleTest cases keep ctest's default, 1500 s).
if(IBR_SANITIZE)
  get_property(ibr_all_tests DIRECTORY PROPERTY TESTS)
  foreach(t IN LISTS ibr_all_tests)
    get_test_property(${t} TIMEOUT timeout)
    if(timeout)
      math(EXPR timeout "${timeout} * 4")
      set_tests_properties(${t} PROPERTIES TIMEOUT ${timeout})
    endif()
  endforeach()
endif()
