# Test support: the analytic scene (closed-form geometry) and its writer.
add_library(ibr_testdata STATIC support/analytic.cpp support/scratch.cpp)
target_include_directories(ibr_testdata PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ibr_testdata PUBLIC ibr_scene)

# Ground-truth evaluation shared by the tests and the benchmarks.
add_library(ibr_evaluate STATIC support/skin_score.cpp)
target_include_directories(ibr_evaluate PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ibr_evaluate PUBLIC ibr_render ibr_synth)

add_executable(make-analytic-scene support/make_analytic_scene.cpp)
target_link_libraries(make-analytic-scene PRIVATE ibr_testdata)

# Unit tests: one GoogleTest binary per library module, named after it.
include(GoogleTest)
foreach(t test_json_io test_file_io test_image test_camera test_warp test_scene test_importers
          test_synth)
  add_executable(${t} unit/${t}.cpp)
  target_link_libraries(${t} PRIVATE ibr_testdata GTest::gtest_main)
  gtest_discover_tests(${t} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60)
endforeach()
target_link_libraries(test_synth PRIVATE ibr_synth)

add_executable(test_render unit/test_render.cpp)
target_link_libraries(test_render PRIVATE ibr_testdata ibr_render GTest::gtest_main)
gtest_discover_tests(test_render WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60)

add_executable(test_normals unit/test_normals.cpp)
target_link_libraries(test_normals PRIVATE ibr_testdata ibr_render GTest::gtest_main)
gtest_discover_tests(test_normals WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60)

add_executable(test_state unit/test_state.cpp)
target_link_libraries(test_state PRIVATE ibr_testdata ibr_render GTest::gtest_main)
gtest_discover_tests(test_state WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60)

add_executable(test_edit unit/test_edit.cpp)
target_link_libraries(test_edit PRIVATE ibr_testdata ibr_edit ibr_evaluate GTest::gtest_main)
gtest_discover_tests(test_edit WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60)

add_executable(test_paint_canvas unit/test_paint_canvas.cpp)
target_link_libraries(test_paint_canvas PRIVATE ibr_testdata ibr_edit GTest::gtest_main)
gtest_discover_tests(test_paint_canvas WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60)

add_executable(test_import unit/test_import.cpp)
target_link_libraries(test_import PRIVATE ibr_testdata ibr_edit ibr_synth GTest::gtest_main)
gtest_discover_tests(test_import WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60)

add_executable(test_paint unit/test_paint.cpp)
target_link_libraries(test_paint PRIVATE ibr_testdata ibr_edit ibr_synth GTest::gtest_main)
gtest_discover_tests(test_paint WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60)

add_executable(test_synth_render unit/test_synth_render.cpp)
target_link_libraries(test_synth_render PRIVATE ibr_testdata ibr_render ibr_synth GTest::gtest_main)
gtest_discover_tests(test_synth_render WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60)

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
               ibr-view ibr-import ibr-paint ibr-relight)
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
