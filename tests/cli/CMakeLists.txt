# End-to-end tests of the real executables (included from tests/CMakeLists.txt, so paths are
# relative to tests/). Every test is named cli.*; all but the fixture run in the fixture
# folder ${IBR_CLI_DATA}, which the fixture test cli.fixture.data fills with the analytic
# scene in the four input formats and with broken inputs made from it
# (cli/make-fixtures.sh). The ibr-render and ibr-synth tests also need the fixture
# cli.synth.fixture.data, which writes two ibr-synth scenes and display camera files into
# synth/ there (cli/make-synth-fixtures.sh); the ibr-cut and ibr-paste tests also the fixture
# cli.cut.fixture.data, which writes edit states into edit/ (cli/make-edit-fixtures.sh); the
# ibr-paint and ibr-relight tests the fixture cli.paint.fixture.data, which writes a teapot
# state with three display views, its renders and broken --ops files into paint/
# (cli/make-paint-fixtures.sh).
# The scripts need bash, coreutils and sed only.
#   ctest -R cli --output-on-failure
find_program(IBR_BASH bash)
if(NOT IBR_BASH)
  message(WARNING "bash not found: the CLI tests (cli.*) are not added")
  return()
endif()

set(IBR_CLI_SCRIPTS ${CMAKE_CURRENT_SOURCE_DIR}/cli)
set(IBR_CLI_DATA ${CMAKE_CURRENT_BINARY_DIR}/cli-data)

add_test(NAME cli.fixture.data
         COMMAND ${IBR_BASH} ${IBR_CLI_SCRIPTS}/make-fixtures.sh
                 $<TARGET_FILE:make-analytic-scene> ${IBR_CLI_DATA}
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(cli.fixture.data PROPERTIES FIXTURES_SETUP ibr_cli_data TIMEOUT 300
                                                 LABELS cli)

# ibr_cli_test(NAME SCRIPT ARGS...): cli.NAME runs cli/SCRIPT ARGS... in the fixture folder,
# after the fixtures IBR_CLI_FIXTURES (default ibr_cli_data; the ibr-render and ibr-synth
# tests also need ibr_cli_synth).
set(IBR_CLI_FIXTURES ibr_cli_data)
function(ibr_cli_test name script)
  add_test(NAME cli.${name} COMMAND ${IBR_BASH} ${IBR_CLI_SCRIPTS}/${script} ${ARGN}
           WORKING_DIRECTORY ${IBR_CLI_DATA})
  # A script that cannot run (a client not installed) exits 77: ctest reports it skipped.
  set_tests_properties(cli.${name} PROPERTIES FIXTURES_REQUIRED "${IBR_CLI_FIXTURES}" TIMEOUT 300
                                              LABELS cli SKIP_RETURN_CODE 77)
endfunction()

# ibr_cli_error(NAME TOOL CODE REGEX OUTPUT ARGS...): cli.NAME runs TOOL ARGS... through
# cli/expect-error.sh: exit status CODE, one "TOOL: error: " line on stderr matching the
# extended regex REGEX, nothing on stdout, and OUTPUT ("-": none) not created. "@OUT@" in
# OUTPUT and ARGS is the test's own fresh output folder, err/NAME; an argument "@EMPTY@" is
# the empty string.
function(ibr_cli_error name tool code regex output)
  set(dir err/${name})
  string(REPLACE "@OUT@" "${dir}" output "${output}")
  string(REPLACE "@OUT@" "${dir}" regex "${regex}")
  set(args ${ARGN})
  list(TRANSFORM args REPLACE "@OUT@" "${dir}")
  ibr_cli_test(${name} expect-error.sh --code ${code} --fresh ${dir} ${tool} "${regex}" ${output}
               -- $<TARGET_FILE:${tool}> ${args})
endfunction()

# --- help, version, man pages ---------------------------------------------------------------
foreach(tool ibr-scene ibr-info ibr-render ibr-synth ibr-cut ibr-paste ibr-layer ibr-skin
             ibr-view ibr-import ibr-paint ibr-relight ibr-fill ibr-export)
  string(REPLACE "ibr-" "" short ${tool})
  ibr_cli_test(${short}.help check-help.sh $<TARGET_FILE:${tool}> ${tool})
  ibr_cli_test(${short}.man_options check-man-options.sh $<TARGET_FILE:${tool}>
               ${PROJECT_SOURCE_DIR}/man/${tool}.1)
endforeach()
# The tools with subcommands: their man page describes each, and its options.
foreach(tool ibr-layer ibr-view)
  string(REPLACE "ibr-" "" short ${tool})
  ibr_cli_test(${short}.man_subcommands check-man-subcommands.sh $<TARGET_FILE:${tool}>
               ${PROJECT_SOURCE_DIR}/man/${tool}.1)
endforeach()
# docs/cli.md, the consistency table: options and defaults as every --help prints them.
set(ibr_cli_doc_tools)
foreach(tool ibr-scene ibr-info ibr-render ibr-synth ibr-cut ibr-paste ibr-layer ibr-skin
             ibr-view ibr-import ibr-paint ibr-relight ibr-fill ibr-export)
  list(APPEND ibr_cli_doc_tools $<TARGET_FILE:${tool}>)
endforeach()
ibr_cli_test(cli_doc check-cli-doc.sh ${PROJECT_SOURCE_DIR}/docs/cli.md ${ibr_cli_doc_tools})
ibr_cli_test(man.groff check-man-groff.sh ${PROJECT_SOURCE_DIR}/man)
set_tests_properties(cli.man.groff PROPERTIES SKIP_RETURN_CODE 77)
# Every ```sh block of README runs as written, in order, in one fresh folder.
ibr_cli_test(readme check-readme.sh $<TARGET_FILE_DIR:ibr-render> ${PROJECT_SOURCE_DIR}/README.md)
# docs/errors.md (scripts/errors-doc) lists every error test below.
ibr_cli_test(errors_doc check-errors-doc.sh ${CMAKE_CTEST_COMMAND} ${CMAKE_BINARY_DIR}
             ${PROJECT_SOURCE_DIR}/docs/errors.md)

# --- the installed layout (cmake/install.cmake) and the documents --------------------------
# cli.install.fixture installs the build into build/install-test; the others use it from there.
set(IBR_INSTALL_TEST_PREFIX ${CMAKE_BINARY_DIR}/install-test)
add_test(NAME cli.install.fixture
         COMMAND ${IBR_BASH} ${IBR_CLI_SCRIPTS}/check-install.sh install ${CMAKE_COMMAND}
                 ${CMAKE_BINARY_DIR} ${IBR_INSTALL_TEST_PREFIX})
set_tests_properties(cli.install.fixture PROPERTIES FIXTURES_SETUP ibr_install LABELS cli)
foreach(check tools man cmake pkgconfig)
  set(args ${IBR_INSTALL_TEST_PREFIX})
  if(check STREQUAL cmake)
    list(APPEND args ${CMAKE_COMMAND} ${CMAKE_CXX_COMPILER})
  elseif(check STREQUAL pkgconfig)
    list(APPEND args ${CMAKE_CXX_COMPILER})
  endif()
  add_test(NAME cli.install.${check}
           COMMAND ${IBR_BASH} ${IBR_CLI_SCRIPTS}/check-install.sh ${check} ${args})
  set_tests_properties(cli.install.${check} PROPERTIES FIXTURES_REQUIRED ibr_install TIMEOUT 300
                                                       SKIP_RETURN_CODE 77 LABELS cli)
endforeach()
# docs/state.md's Python mask decoder on a state the tools wrote.
add_test(NAME cli.docs.state_masks
         COMMAND ${IBR_BASH} ${IBR_CLI_SCRIPTS}/check-state-doc.sh $<TARGET_FILE:ibr-synth>
                 $<TARGET_FILE:ibr-cut> ${PROJECT_SOURCE_DIR}/docs/state.md)
set_tests_properties(cli.docs.state_masks PROPERTIES SKIP_RETURN_CODE 77 LABELS cli)
# Every "docs/design.md §N" in the tracked files names a section of docs/design.md.
add_test(NAME cli.docs.design_refs
         COMMAND ${IBR_BASH} ${IBR_CLI_SCRIPTS}/check-design-refs.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.docs.design_refs PROPERTIES SKIP_RETURN_CODE 77 LABELS cli)
# No top-level function of lib/ or tools/ is over 120 lines (cli/check-function-length.py).
find_program(IBR_PYTHON3 python3)
if(IBR_PYTHON3)
  add_test(NAME cli.function_length
           COMMAND ${IBR_PYTHON3} ${IBR_CLI_SCRIPTS}/check-function-length.py ${PROJECT_SOURCE_DIR})
else()
  add_test(NAME cli.function_length
           COMMAND ${IBR_BASH} -c "echo 'skipped: python3 not found'; exit 77")
endif()
set_tests_properties(cli.function_length PROPERTIES SKIP_RETURN_CODE 77 LABELS cli)

# --- ibr-scene: conversions and --check ------------------------------------------------------
foreach(format transforms colmap list)
  ibr_cli_test(scene.convert.${format} check-convert.sh $<TARGET_FILE:ibr-scene> ${format})
endforeach()
ibr_cli_test(scene.convert.stdout check-stdout.sh $<TARGET_FILE:ibr-scene>)
ibr_cli_test(scene.inputs_unchanged check-inputs-unchanged.sh $<TARGET_FILE:ibr-scene>
             $<TARGET_FILE:ibr-info>)
ibr_cli_test(scene.keeps_existing_output check-keeps-output.sh $<TARGET_FILE:ibr-scene>
             $<TARGET_FILE:ibr-info>)

# --- ibr-info ---------------------------------------------------------------------------------
foreach(mode text json sheet)
  ibr_cli_test(info.${mode} check-info.sh $<TARGET_FILE:ibr-info> ${mode})
endforeach()

# --- usage errors (exit 2) --------------------------------------------------------------------
ibr_cli_error(scene.usage.unknown_flag ibr-scene 2 [[not expected: --bogus]] -
              --bogus)
ibr_cli_error(scene.usage.no_mode ibr-scene 2 [[give one of --from-transforms]] -
              -o @OUT@/scene.json)
ibr_cli_error(scene.usage.colmap_without_depth_dir ibr-scene 2 [[--from-colmap needs --depth-dir]]
              @OUT@/scene.json --from-colmap colmap/sparse -o @OUT@/scene.json)
ibr_cli_error(scene.usage.conversion_without_output ibr-scene 2 [[needs -o/--output]] -
              --from-list list/list.txt)
ibr_cli_error(scene.usage.two_modes ibr-scene 2 [[--from-transforms excludes --from-list]]
              @OUT@/scene.json
              --from-transforms transforms/transforms.json --from-list list/list.txt
              -o @OUT@/scene.json)
ibr_cli_error(scene.usage.check_with_output ibr-scene 2 [[--check writes no output]]
              @OUT@/scene.json --check native/scene.json -o @OUT@/scene.json)
ibr_cli_error(scene.usage.bad_depth_scale ibr-scene 2 [[--depth-scale]] @OUT@/scene.json
              --from-colmap colmap/sparse --depth-dir colmap/depth --depth-scale -1
              -o @OUT@/scene.json)
ibr_cli_error(info.usage.unknown_flag ibr-info 2 [[not expected: --bogus]] -
              -s native/scene.json --bogus)
ibr_cli_error(info.usage.no_scene ibr-info 2 [[--scene is required]] -)
ibr_cli_error(info.usage.thumb_out_of_range ibr-info 2 [[--thumb.*not in range]]
              @OUT@/sheet.png -s native/scene.json --sheet @OUT@/sheet.png --thumb 8)

# --- ibr-scene --check of broken manifests (exit 1; no output to write) ------------------------
# ibr_cli_check_error(NAME MANIFEST REGEX)
function(ibr_cli_check_error name manifest regex)
  ibr_cli_error(scene.error.${name} ibr-scene 1 "${regex}" - --check ${manifest})
endfunction()
ibr_cli_check_error(missing_color bad/missing_color.json
                    [[missing_color\.json: components\[0\]\.color: .*native/nope\.png: no such file]])
ibr_cli_check_error(missing_depth bad/missing_depth.json
                    [[missing_depth\.json: components\[0\]\.depth: .*native/nope\.exr: no such file]])
ibr_cli_check_error(size_mismatch bad/size_mismatch.json
                    [[size_mismatch\.json: components\[0\]: color and depth sizes differ \(160x120 vs 80x60\)]])
ibr_cli_check_error(malformed_json bad/malformed.json
                    [[bad/malformed\.json:4:[0-9]+: syntax error]])
ibr_cli_check_error(duplicate_key bad/duplicate_key.json
                    [[bad/duplicate_key\.json:4:[0-9]+: duplicate key "name"]])
ibr_cli_check_error(unknown_field bad/unknown_field.json
                    [[unknown_field\.json: .*unknown field "colour"]])
ibr_cli_check_error(unknown_camera_field bad/unknown_camera_field.json
                    [[components\[0\]\.camera: unknown field "lens"]])
ibr_cli_check_error(two_camera_forms bad/two_camera_forms.json
                    [[components\[0\]\.camera: more than one camera form]])
ibr_cli_check_error(no_camera_form bad/no_camera_form.json
                    [[components\[0\]\.camera: no camera form]])
ibr_cli_check_error(not_orthonormal bad/not_orthonormal.json
                    [[components\[0\]\.camera: .*world_from_camera: rotation is not orthonormal]])
ibr_cli_check_error(reflection bad/reflection.json
                    [[components\[0\]\.camera: .*world_from_camera: rotation is a reflection \(det = -1\)]])
ibr_cli_check_error(singular_p bad/singular_p.json
                    [[components\[0\]\.camera: P is singular]])
ibr_cli_check_error(zero_focal bad/zero_focal.json
                    [[components\[0\]\.camera: .*focal length must be positive \(fx = 0]])
ibr_cli_check_error(negative_focal bad/negative_focal.json
                    [[components\[0\]\.camera: .*focal length must be positive \(fx = 150[.0-9]*, fy = -150]])
ibr_cli_check_error(bad_depth_kind bad/bad_depth_kind.json
                    [[components\[0\]\.depth_kind: must be "range" or "z", got "disparity"]])
ibr_cli_check_error(duplicate_name bad/duplicate_name.json
                    [[components\[1\]\.name: duplicate component name "ref0"]])
ibr_cli_check_error(integer_depth_without_scale bad/integer_depth.json
                    [[integer_depth\.json: components\[0\]\.depth: .*native/ref1\.png: integer depth \(8-bit\) without "depth_scale": its values are likely millimetres. set "depth_scale": 0\.001]])
ibr_cli_check_error(color_image_as_depth bad/color_as_depth.json
                    [[color_as_depth\.json: ref0: .*native/ref1\.png: a color image given as depth]])
ibr_cli_check_error(depth_all_invalid bad/depth_all_invalid.json
                    [[depth_all_invalid\.json: ref0: .*zeros\.bin: depth has no valid pixel]])
ibr_cli_check_error(unreadable_image bad/unreadable_image.json
                    [[components\[0\]\.color: .*x\.png: unreadable image]])
ibr_cli_check_error(unsupported_version bad/version_2.json
                    [[version_2\.json: ibr_scene: unsupported manifest version 2]])
ibr_cli_check_error(not_a_manifest bad/not_a_manifest.json
                    [[not_a_manifest\.json: not an ibr scene manifest \(no "ibr_scene" field\)]])
ibr_cli_check_error(no_such_manifest bad/nope.json
                    [[bad/nope\.json: no such file]])

# --- ibr-scene conversions that fail (exit 1; the output is not created) ---------------------
ibr_cli_error(scene.error.transforms_no_depth_path ibr-scene 1
              [[tf_no_depth_path\.json: frames\[1\]: no depth_file_path]] @OUT@/scene.json
              --from-transforms bad/tf_no_depth_path.json -o @OUT@/scene.json)
ibr_cli_error(scene.error.transforms_missing_color ibr-scene 1
              [[tf_missing_color\.json: frames\[1\]\.file_path: .*images/nope\.png: no such file]]
              @OUT@/scene.json --from-transforms bad/tf_missing_color.json -o @OUT@/scene.json)
ibr_cli_error(scene.error.transforms_missing_depth ibr-scene 1
              [[tf_missing_depth\.json: .*depth/nope\.exr: no such file]]
              @OUT@/scene.json --from-transforms bad/tf_missing_depth.json -o @OUT@/scene.json)
ibr_cli_error(scene.error.colmap_unsupported_model ibr-scene 1
              [[cameras\.txt:2: camera model OPENCV is not supported]] @OUT@/scene.json
              --from-colmap bad/colmap_opencv/sparse --image-dir colmap/images
              --depth-dir colmap/depth -o @OUT@/scene.json)
ibr_cli_error(scene.error.colmap_missing_depth ibr-scene 1
              [[images\.txt:[0-9]+: no depth map for ref1\.png in bad/colmap_depth_missing]]
              @OUT@/scene.json --from-colmap colmap/sparse --depth-dir bad/colmap_depth_missing
              -o @OUT@/scene.json)
ibr_cli_error(scene.error.list_one_path ibr-scene 1
              [[list_one_path\.txt:3: expected two paths]] @OUT@/scene.json
              --from-list bad/list_one_path.txt -o @OUT@/scene.json)
ibr_cli_error(scene.error.list_no_eyep ibr-scene 1
              [[list_no_eyep\.txt:1: .*native/ref0\.exr: no 3-number header attribute ibr:eyep]]
              @OUT@/scene.json --from-list bad/list_no_eyep.txt -o @OUT@/scene.json)
ibr_cli_error(scene.error.no_such_input ibr-scene 1
              [[bad/nope\.txt: no such file]] @OUT@/scene.json
              --from-list bad/nope.txt -o @OUT@/scene.json)
ibr_cli_error(scene.error.output_folder_missing ibr-scene 1
              [[@OUT@/missing/scene\.json: cannot write: folder does not exist]]
              @OUT@/missing/scene.json --from-list list/list.txt -o @OUT@/missing/scene.json)
ibr_cli_error(scene.error.output_is_folder ibr-scene 1
              [[: cannot write: is a folder]] -
              --from-list list/list.txt -o out)

# --- ibr-info failures (exit 1; no sheet written) --------------------------------------------
ibr_cli_error(info.error.missing_color ibr-info 1
              [[components\[0\]\.color: .*native/nope\.png: no such file]] @OUT@/sheet.png
              -s bad/missing_color.json --sheet @OUT@/sheet.png)
ibr_cli_error(info.error.malformed_json ibr-info 1
              [[bad/malformed\.json:4:[0-9]+: syntax error]] @OUT@/sheet.png
              -s bad/malformed.json --sheet @OUT@/sheet.png)
ibr_cli_error(info.error.sheet_format ibr-info 1
              [[sheet\.txt: unsupported output format]] @OUT@/sheet.txt
              -s native/scene.json --sheet @OUT@/sheet.txt)
ibr_cli_error(info.error.sheet_folder_missing ibr-info 1
              [[missing/sheet\.png: cannot write: folder does not exist]] @OUT@/missing/sheet.png
              -s native/scene.json --sheet @OUT@/missing/sheet.png)

# --- regressions of bugs found by these tests -------------------------------------------------
# libpng printed "libpng error: ..." on stderr itself, a second line besides ibr's own.
ibr_cli_check_error(truncated_png bad/truncated_png.json
                    [[truncated\.png: unreadable image]])
# COLMAP cameras.txt WIDTH HEIGHT must agree with the images' size.
ibr_cli_error(scene.error.colmap_camera_size ibr-scene 1
              [[320.*240|320x240]] @OUT@/scene.json
              --from-colmap bad/colmap_wrong_size/sparse --image-dir colmap/images
              --depth-dir colmap/depth -o @OUT@/scene.json)
# A missing COLMAP image is reported against images.txt, not the (unwritten) output manifest.
ibr_cli_error(scene.error.colmap_missing_color ibr-scene 1
              [[images\.txt:[0-9]+: .*nope\.png: no such file]] @OUT@/scene.json
              --from-colmap bad/colmap_missing_color/sparse --image-dir colmap/images
              --depth-dir bad/colmap_missing_color -o @OUT@/scene.json)
# -o naming the conversion's own input is refused.
ibr_cli_test(scene.error.output_is_input check-output-is-input.sh $<TARGET_FILE:ibr-scene>)

# --- truncated and corrupted files of each format a scene is read from (bad/, make-fixtures.sh)
ibr_cli_check_error(truncated_exr bad/truncated_exr.json
                    [[truncated_exr\.json: ref0: bad/truncated\.exr: unreadable image: .*Unexpected end of file]])
ibr_cli_check_error(exr_bad_magic bad/exr_bad_magic.json
                    [[components\[0\]\.depth: bad/bad_magic\.exr: unreadable image: .*is not an OpenEXR file]])
ibr_cli_check_error(exr_corrupt bad/exr_corrupt.json
                    [[exr_corrupt\.json: ref0: bad/corrupt\.exr: unreadable image: .*decompression]])
ibr_cli_check_error(truncated_colmap_depth bad/truncated_colmap_depth.json
                    [[components\[0\]\.depth: bad/truncated\.bin: COLMAP depth map is truncated]])
ibr_cli_check_error(truncated_manifest bad/truncated_manifest.json
                    [[bad/truncated_manifest\.json:[0-9]+:[0-9]+: syntax error]])
ibr_cli_error(scene.error.transforms_truncated ibr-scene 1
              [[bad/tf_truncated\.json:[0-9]+:[0-9]+: syntax error .*unexpected end of input]]
              @OUT@/scene.json --from-transforms bad/tf_truncated.json -o @OUT@/scene.json)
ibr_cli_error(scene.error.colmap_cameras_truncated ibr-scene 1
              [[colmap_cameras_truncated/sparse/cameras\.txt:2: expected a number for cx]]
              @OUT@/scene.json --from-colmap bad/colmap_cameras_truncated/sparse
              --image-dir colmap/images --depth-dir colmap/depth -o @OUT@/scene.json)
ibr_cli_error(scene.error.colmap_images_truncated ibr-scene 1
              [[colmap_images_truncated/sparse/images\.txt:[0-9]+: expected CAMERA_ID NAME after the pose]]
              @OUT@/scene.json --from-colmap bad/colmap_images_truncated/sparse
              --image-dir colmap/images --depth-dir colmap/depth -o @OUT@/scene.json)
# A folder where a file is expected.
ibr_cli_error(scene.error.input_is_folder ibr-scene 1 [[list: is a folder, not a file]]
              @OUT@/scene.json --from-list list -o @OUT@/scene.json)
ibr_cli_error(info.error.scene_is_folder ibr-info 1 [[native: is a folder, not a file]] -
              -s native)

# --- ibr-synth: scenes with ground truth (the fixture writes synth/ for the render tests) ----
add_test(NAME cli.synth.fixture.data
         COMMAND ${IBR_BASH} ${IBR_CLI_SCRIPTS}/make-synth-fixtures.sh $<TARGET_FILE:ibr-synth>
                 $<TARGET_FILE:ibr-scene> synth
         WORKING_DIRECTORY ${IBR_CLI_DATA})
set_tests_properties(cli.synth.fixture.data PROPERTIES FIXTURES_SETUP ibr_cli_synth
                     FIXTURES_REQUIRED ibr_cli_data TIMEOUT 300 LABELS cli)
set(IBR_CLI_FIXTURES ibr_cli_data ibr_cli_synth)  # every test below needs synth/

foreach(case list ground_truth without deterministic layout_front)
  ibr_cli_test(synth.${case} check-synth.sh $<TARGET_FILE:ibr-synth> ${case})
endforeach()
ibr_cli_test(synth.many_views check-synth.sh $<TARGET_FILE:ibr-synth> many_views
             $<TARGET_FILE:ibr-scene>)
ibr_cli_test(synth.depth_noise check-synth.sh $<TARGET_FILE:ibr-synth> depth_noise
             $<TARGET_FILE:ibr-info>)
ibr_cli_error(synth.usage.bad_depth_noise ibr-synth 2
              [[--depth-noise: 'loud' is not a depth noise \(none, mvs, kinect, or a,b,c]]
              @OUT@/scene dining -o @OUT@/scene --depth-noise loud)
ibr_cli_error(synth.usage.depth_noise_with_render ibr-synth 2
              [[--depth-noise and --seed go with a scene, not --render]] @OUT@/gt.png dining
              --render synth/cam/ok.json -o @OUT@/gt.png --seed 3)

ibr_cli_error(synth.usage.no_name ibr-synth 2 [[give a scene name \(or --list\)]] @OUT@/scene
              -o @OUT@/scene)
ibr_cli_error(synth.usage.no_output ibr-synth 2 [[-o/--output is required]] - dining)
ibr_cli_error(synth.usage.without_without_render ibr-synth 2 [[--without and --aov go with --render]]
              @OUT@/scene dining -o @OUT@/scene --without plate0)
ibr_cli_error(synth.usage.aov_without_render ibr-synth 2 [[--without and --aov go with --render]]
              @OUT@/scene dining -o @OUT@/scene --aov Z)
ibr_cli_error(synth.usage.bad_size ibr-synth 2 [[--size expects WxH]] @OUT@/scene
              dining -o @OUT@/scene --size 160)
ibr_cli_error(synth.usage.bad_size_zero ibr-synth 2 [[--size]] @OUT@/scene
              dining -o @OUT@/scene --size 0x0)
ibr_cli_error(synth.usage.views_zero ibr-synth 2 [[--views: .*0]] @OUT@/scene
              dining -o @OUT@/scene --views 0)
ibr_cli_error(synth.usage.views_257 ibr-synth 2 [[--views: Value 257 not in range 1 to 256]]
              @OUT@/scene dining -o @OUT@/scene --views 257)
ibr_cli_error(synth.usage.unknown_layout ibr-synth 2 [[--layout: spiral not in \{front,arc,walk\}]]
              @OUT@/scene dining -o @OUT@/scene --layout spiral)
ibr_cli_error(synth.usage.unknown_aov ibr-synth 2 [[--aov: unknown AOV "depth" \(Z, object\)]]
              @OUT@/gt.exr dining --render synth/cam/ok.json -o @OUT@/gt.exr --aov depth)
ibr_cli_error(synth.usage.unknown_flag ibr-synth 2 [[not expected: --bogus]] - dining --bogus)
ibr_cli_error(synth.error.unknown_scene ibr-synth 1
              [[unknown scene "diner" \(scenes: dining, teapot, statue, office\)]] @OUT@/scene
              diner -o @OUT@/scene)
ibr_cli_error(synth.error.unknown_scene_render ibr-synth 1 [[unknown scene "diner"]] @OUT@/gt.png
              diner --render synth/cam/ok.json -o @OUT@/gt.png)
ibr_cli_error(synth.error.unknown_object ibr-synth 1
              [[unknown object "plate9" in scene dining \(objects: floor, .*plate0.*\)]] @OUT@/gt.png
              dining --render synth/cam/ok.json --without plate0,plate9 -o @OUT@/gt.png)
ibr_cli_error(synth.error.camera_width_zero ibr-synth 1
              [[synth/cam/width_zero\.json: width and height must be in 1\.\.65536, got 0x120]]
              @OUT@/gt.png dining --render synth/cam/width_zero.json -o @OUT@/gt.png)
ibr_cli_error(synth.error.no_such_camera ibr-synth 1 [[synth/cam/nope\.json: no such file]]
              @OUT@/gt.png dining --render synth/cam/nope.json -o @OUT@/gt.png)
ibr_cli_error(synth.error.output_folder_missing ibr-synth 1
              [[@OUT@/missing/gt\.png: cannot write: folder does not exist]] @OUT@/missing/gt.png
              dining --render synth/cam/ok.json -o @OUT@/missing/gt.png)

# --- ibr-render: modes, AOVs, --stats and the economy of docs/design.md §7, determinism ----------------
foreach(mode point line triangle)
  ibr_cli_test(render.mode.${mode} check-render.sh $<TARGET_FILE:ibr-render> mode ${mode})
endforeach()
foreach(case aov stats options size from_ref keeps_output cache far_camera)
  ibr_cli_test(render.${case} check-render.sh $<TARGET_FILE:ibr-render> ${case})
endforeach()
foreach(case disable unread aov point)
  ibr_cli_test(render.economy.${case} check-render.sh $<TARGET_FILE:ibr-render> economy_${case})
endforeach()
foreach(format png exr)
  foreach(mode point triangle)
    ibr_cli_test(render.deterministic.${mode}_${format} check-render.sh $<TARGET_FILE:ibr-render>
                 deterministic ${format} ${mode})
  endforeach()
endforeach()
foreach(mode triangle line)
  ibr_cli_test(render.threads.${mode} check-render.sh $<TARGET_FILE:ibr-render> threads ${mode})
endforeach()

# ibr_cli_render_error(NAME CODE REGEX OUTPUT ARGS...): ibr-render -s synth/dining/scene.json
# ARGS... fails with CODE (see ibr_cli_error).
function(ibr_cli_render_error name code regex output)
  ibr_cli_error(render.${name} ibr-render ${code} "${regex}" "${output}"
                -s synth/dining/scene.json ${ARGN})
endfunction()
ibr_cli_render_error(usage.unknown_mode 2 [[--mode: quad not in \{point,line,triangle\}]]
                     @OUT@/out.png --mode quad -o @OUT@/out.png)
ibr_cli_render_error(usage.aov_png 2 [[--aov needs an \.exr output]] @OUT@/out.png
                     --aov Z -o @OUT@/out.png)
ibr_cli_render_error(usage.unknown_aov 2 [[--aov: unknown AOV "depth" \(Z, component, source, layer\)]]
                     @OUT@/out.exr --aov Z,depth -o @OUT@/out.exr)
ibr_cli_render_error(usage.output_tga 2 [[-o must end in \.png or \.exr]] @OUT@/out.tga
                     -o @OUT@/out.tga)
# (No "]" in a regex here: an unbalanced bracket stops CMake from splitting the list of args.)
ibr_cli_render_error(usage.threshold_zero 2 [[--threshold must be in \(0, 1.]] @OUT@/out.png
                     --threshold 0 -o @OUT@/out.png)
ibr_cli_render_error(usage.threshold_above_one 2 [[--threshold must be in \(0, 1.]]
                     @OUT@/out.png --threshold 1.5 -o @OUT@/out.png)
ibr_cli_render_error(usage.width_zero 2 [[--width: .*0]] @OUT@/out.png
                     --width 0 -o @OUT@/out.png)
ibr_cli_render_error(usage.size_and_width 2 [[give --size or --width/--height, not both]]
                     @OUT@/out.png --size 80x60 --width 80 -o @OUT@/out.png)
ibr_cli_render_error(usage.bad_size 2 [[--size expects WxH, integers in 1\.\.16384]] @OUT@/out.png
                     --size 80 -o @OUT@/out.png)
ibr_cli_render_error(usage.from_ref_and_view 2 [[give one of --view, --camera, --from-ref]]
                     @OUT@/out.png --from-ref ref0 --view main -o @OUT@/out.png)
ibr_cli_render_error(error.from_ref_unknown 1 [[no reference "ref7" \(components: ref0, ref1\)]]
                     @OUT@/out.png --from-ref ref7 -o @OUT@/out.png)
ibr_cli_render_error(error.from_ref_out_of_range 1 [[reference 2 out of range \(0\.\.1\)]]
                     @OUT@/out.png --from-ref 2 -o @OUT@/out.png)
ibr_cli_render_error(usage.bad_magnify 2 [[--magnify expects X,Y]] @OUT@/out.png
                     --magnify 80 -o @OUT@/out.png)
ibr_cli_render_error(usage.no_output 2 [[--output is required]] -)
ibr_cli_render_error(usage.unknown_flag 2 [[not expected: --bogus]] @OUT@/out.png
                     --bogus -o @OUT@/out.png)
ibr_cli_error(render.usage.no_scene ibr-render 2 [[--scene is required]] @OUT@/out.png
              -o @OUT@/out.png)
ibr_cli_error(render.usage.fill_and_no_fill ibr-render 2 [[--fill-holes excludes --no-fill]]
              @OUT@/out.png -s synth/dining/scene.json --fill-holes --no-fill -o @OUT@/out.png)
ibr_cli_render_error(error.camera_width_zero 1
                     [[synth/cam/width_zero\.json: width and height must be in 1\.\.65536, got 0x120]]
                     @OUT@/out.png --camera synth/cam/width_zero.json -o @OUT@/out.png)
ibr_cli_render_error(error.camera_height_negative 1
                     [[synth/cam/height_negative\.json: width and height must be in 1\.\.65536, got 160x-5]]
                     @OUT@/out.png --camera synth/cam/height_negative.json -o @OUT@/out.png)
ibr_cli_render_error(error.camera_width_fraction 1
                     [[synth/cam/width_fraction\.json: width: expected an integer, got 160\.5]]
                     @OUT@/out.png --camera synth/cam/width_fraction.json -o @OUT@/out.png)
ibr_cli_render_error(error.camera_width_string 1
                     [[synth/cam/width_string\.json: width: expected an integer, got "160"]]
                     @OUT@/out.png --camera synth/cam/width_string.json -o @OUT@/out.png)
ibr_cli_render_error(error.camera_malformed 1 [[synth/cam/malformed\.json:4:[0-9]+: syntax error]]
                     @OUT@/out.png --camera synth/cam/malformed.json -o @OUT@/out.png)
ibr_cli_render_error(error.camera_no_form 1 [[synth/cam/no_form\.json: no camera form]]
                     @OUT@/out.png --camera synth/cam/no_form.json -o @OUT@/out.png)
ibr_cli_render_error(error.render_over_limit 1
                     [[a 300x300 render needs 2 MB of render targets, over the limit of 1 MB \(raise it with --max-image-mb\)]]
                     @OUT@/out.png --width 300 --height 300 --max-image-mb 1 -o @OUT@/out.png)
ibr_cli_render_error(error.render_over_limit_points 1
                     [[a 600x600 render needs 7 MB of render targets, over the limit of 4 MB \(raise it with --max-image-mb\)]]
                     @OUT@/out.png --mode point --width 300 --height 300 --supersample 2
                     --max-image-mb 4 -o @OUT@/out.png)
ibr_cli_render_error(error.camera_truncated 1
                     [[synth/cam/truncated\.json:[0-9]+:[0-9]+: syntax error .*unexpected end of input]]
                     @OUT@/out.png --camera synth/cam/truncated.json -o @OUT@/out.png)
ibr_cli_render_error(error.camera_is_folder 1 [[synth/cam: is a folder, not a file]]
                     @OUT@/out.png --camera synth/cam -o @OUT@/out.png)
ibr_cli_render_error(error.no_such_camera 1 [[synth/cam/nope\.json: no such file]]
                     @OUT@/out.png --camera synth/cam/nope.json -o @OUT@/out.png)
ibr_cli_error(render.error.no_such_scene ibr-render 1 [[synth/nope\.json: no such file]]
              @OUT@/out.png -s synth/nope.json -o @OUT@/out.png)
ibr_cli_render_error(error.output_folder_missing 1
                     [[@OUT@/missing/out\.png: cannot write: folder does not exist]]
                     @OUT@/missing/out.png -o @OUT@/missing/out.png)
ibr_cli_render_error(error.output_is_folder 1 [[synth/folder\.png: cannot write: is a folder]] -
                     -o synth/folder.png)
ibr_cli_render_error(usage.max_image_mb_zero 2 [[--max-image-mb: Value 0 not in range]] @OUT@/out.png
                     --max-image-mb 0 -o @OUT@/out.png)
ibr_cli_render_error(error.disable_unknown 1
                     [[--disable: no component named "ref9" \(components: ref0, ref1\)]] @OUT@/out.png
                     --disable ref0,ref9 -o @OUT@/out.png)
ibr_cli_render_error(error.magnify_outside 1 [[--magnify: -?[0-9]+,-?[0-9]+ is outside the [0-9]+x[0-9]+ display]]
                     @OUT@/out.png --magnify 500,500 -o @OUT@/out.png)
ibr_cli_render_error(error.magnify_negative 1 [[--magnify: -?[0-9]+,-?[0-9]+ is outside the [0-9]+x[0-9]+ display]]
                     @OUT@/out.png --magnify -1,60 -o @OUT@/out.png)

# --- ibr-cut, ibr-paste: selections, classification, the clipboard, layers (docs/design.md §6.2-6.4) --
# The fixture writes edit states of synth/dining (and broken ones) into edit/.
add_test(NAME cli.cut.fixture.data
         COMMAND ${IBR_BASH} ${IBR_CLI_SCRIPTS}/make-edit-fixtures.sh $<TARGET_FILE:ibr-cut>
                 $<TARGET_FILE:ibr-paste> $<TARGET_FILE:ibr-render> edit
         WORKING_DIRECTORY ${IBR_CLI_DATA})
set_tests_properties(cli.cut.fixture.data PROPERTIES FIXTURES_SETUP ibr_cli_edit
                     FIXTURES_REQUIRED "ibr_cli_data;ibr_cli_synth" TIMEOUT 300 LABELS cli)
set(IBR_CLI_FIXTURES ibr_cli_data ibr_cli_synth ibr_cli_edit)

foreach(case box copy more stats selection_png shapes deterministic inputs_unchanged keeps_output
             render whole)
  ibr_cli_test(cut.${case} check-cut.sh $<TARGET_FILE:ibr-cut> $<TARGET_FILE:ibr-paste>
               $<TARGET_FILE:ibr-render> ${case})
endforeach()
foreach(case layers pipe render)
  ibr_cli_test(paste.${case} check-cut.sh $<TARGET_FILE:ibr-cut> $<TARGET_FILE:ibr-paste>
               $<TARGET_FILE:ibr-render> paste_${case})
endforeach()

# ibr_cli_cut_error(NAME CODE REGEX ARGS...): ibr-cut -s synth/dining/scene.json ARGS...
# -o @OUT@/state.json fails with CODE and writes no state (see ibr_cli_error); likewise
# ibr_cli_paste_error for ibr-paste. A ";" in an argument is written $<SEMICOLON> (CMake
# splits lists at ";").
function(ibr_cli_cut_error name code regex)
  ibr_cli_error(cut.${name} ibr-cut ${code} "${regex}" @OUT@/state.json
                -s synth/dining/scene.json ${ARGN} -o @OUT@/state.json)
endfunction()
function(ibr_cli_paste_error name code regex)
  ibr_cli_error(paste.${name} ibr-paste ${code} "${regex}" @OUT@/state.json
                -s synth/dining/scene.json ${ARGN} -o @OUT@/state.json)
endfunction()
# Usage errors (exit 2): malformed selections are refused before any file is read.
ibr_cli_cut_error(usage.no_selection 2 [[give a selection: --box, --ellipse, --polygon.* --mask]])
ibr_cli_cut_error(usage.box_three_numbers 2 [[--box: "1,2,3" is not 4 comma-separated numbers]]
                  --box 1,2,3)
ibr_cli_cut_error(usage.polygon_bad_point 2 [[--polygon: "1,2.3": expected "x,y.x,y.\.\.\."]]
                  --polygon 1,2$<SEMICOLON>3)
ibr_cli_cut_error(usage.polygon_two_points 2 [[--polygon: needs at least 3 points, got 2]]
                  --polygon 1,2$<SEMICOLON>3,4)
ibr_cli_cut_error(usage.scissors_one_point 2 [[--scissors: needs at least 2 points, got 1]]
                  --scissors 45,70)
ibr_cli_cut_error(usage.ellipse_zero_radius 2 [[--ellipse: radii must be positive]]
                  --ellipse 1,2,0,3)
ibr_cli_cut_error(usage.tolerance_zero 2 [[--tolerance]] --box 40,40,100,90 --tolerance 0)
ibr_cli_cut_error(usage.ref_mask_no_path 2 [[--ref-mask ref1: give NAME=PATH]] --ref-mask ref1)
ibr_cli_cut_error(usage.whole_limit_alone 2 [[--whole-limit needs --whole]]
                  --box 40,40,100,90 --whole-limit 1)
ibr_cli_cut_error(usage.view_and_from_ref 2 [[--view excludes --from-ref]]
                  --box 40,40,100,90 --view main --from-ref ref0)
# Failures (exit 1).
ibr_cli_cut_error(error.other_scene 1
                  [[edit/teapot\.json: scenes\[0\]: the state was made from scene synth/teapot/scene\.json, not from synth/dining/scene\.json]]
                  -i edit/teapot.json --box 40,40,100,90)
ibr_cli_cut_error(error.active_layer_out_of_range 1
                  [[edit/active_layer_3\.json: active_layer: layer 3 out of range \(0\.\.0\)]]
                  -i edit/active_layer_3.json --box 40,40,100,90)
ibr_cli_cut_error(error.mask_short 1
                  [[edit/mask_short\.json: layers\[0\]\.sublayers\[0\]\.masks\.ref0: .*1 of .*19200 pixels]]
                  -i edit/mask_short.json --box 40,40,100,90)
ibr_cli_cut_error(error.mask_base64 1
                  [[edit/mask_base64\.json: layers\[0\]\.sublayers\[0\]\.masks\.ref1: .*base64]]
                  -i edit/mask_base64.json --box 40,40,100,90)
ibr_cli_cut_error(error.ref_mask_unknown 1 [[--ref-mask: no reference "refx" \(references: ref0]]
                  --ref-mask refx=edit/zero.png)
ibr_cli_cut_error(error.ref_mask_size 1 [[edit/small\.png: mask is 80x60, reference "ref1" is 160x120]]
                  --ref-mask ref1=edit/small.png)
ibr_cli_cut_error(error.from_ref_unknown 1 [[no reference "refx" \(references: ref0]]
                  --box 40,40,100,90 --from-ref refx)
ibr_cli_cut_error(error.box_outside 1 [[--box lies outside the 160x120 display view "main"]]
                  --box 1000,1000,2000,2000)
ibr_cli_cut_error(error.ellipse_outside 1 [[--ellipse lies outside the 160x120 display view "main"]]
                  --ellipse -50,60,20,20)
ibr_cli_cut_error(error.empty_selection 1 [[selection is empty: --box 10\.1,10\.1,10\.2,10\.2 selects no pixel]]
                  --box 10.1,10.1,10.2,10.2)
ibr_cli_cut_error(error.empty_mask 1 [[selection is empty: --mask edit/zero\.png selects no pixel]]
                  --mask edit/zero.png)
ibr_cli_cut_error(error.no_hit 1 [[the selection hits no pixel of the active layer "plates"]]
                  -i edit/paste.json --box 120,95,150,115)
ibr_cli_cut_error(error.no_such_state 1 [[edit/nope\.json: no such file]]
                  -i edit/nope.json --box 40,40,100,90)
ibr_cli_cut_error(error.truncated_state 1 [[edit/truncated\.json:[0-9]+:[0-9]+: syntax error]]
                  -i edit/truncated.json --box 40,40,100,90)
ibr_cli_cut_error(error.state_version 1
                  [[edit/version_3\.json: ibr_state: unsupported state version 3 \(this ibr reads 1 to 2\)]]
                  -i edit/version_3.json --box 40,40,100,90)
ibr_cli_cut_error(error.state_is_folder 1 [[edit: is a folder, not a file]]
                  -i edit --box 40,40,100,90)
ibr_cli_cut_error(error.unknown_view 1 [[no display view "side" \(views: main\)]]
                  --view side --box 40,40,100,90)
ibr_cli_cut_error(error.mask_wrong_size 1
                  [[edit/small\.png: mask is 80x60, the display view is 160x120]]
                  --mask edit/small.png)
ibr_cli_cut_error(error.no_such_mask 1 [[edit/nope\.png: no such file]] --mask edit/nope.png)
ibr_cli_error(cut.error.output_folder_missing ibr-cut 1
              [[@OUT@/missing/state\.json: cannot write: folder does not exist]]
              @OUT@/missing/state.json
              -s synth/dining/scene.json --box 40,40,100,90 -o @OUT@/missing/state.json)
ibr_cli_cut_error(error.selection_folder_missing 1
                  [[@OUT@/missing/sel\.png: cannot write: folder does not exist]]
                  --box 40,40,100,90 --save-selection @OUT@/missing/sel.png)
ibr_cli_cut_error(error.selection_format 2 [[--save-selection must end in \.png]]
                  --box 40,40,100,90 --save-selection @OUT@/sel.txt)

ibr_cli_error(paste.usage.no_output ibr-paste 2 [[--output is required]] -
              -s synth/dining/scene.json -i edit/cut.json)
ibr_cli_paste_error(error.empty_clipboard 1 [[the clipboard is empty]])
ibr_cli_paste_error(error.other_scene 1
                    [[edit/native\.json: scenes\[0\]: the state was made from scene native/scene\.json, not from synth/dining/scene\.json]]
                    -i edit/native.json)
ibr_cli_paste_error(error.active_layer_out_of_range 1
                    [[edit/active_layer_negative\.json: active_layer: layer -1 out of range \(0\.\.0\)]]
                    -i edit/active_layer_negative.json)
ibr_cli_paste_error(error.clipboard_mask_base64 1
                    [[edit/clipboard_base64\.json: clipboard\.sublayers\[0\]\.masks\.ref0: .*base64]]
                    -i edit/clipboard_base64.json)
ibr_cli_paste_error(error.name_taken 1 [[a layer named "layer0" exists already]]
                    -i edit/cut.json --name layer0)
ibr_cli_error(paste.error.output_folder_missing ibr-paste 1
              [[@OUT@/missing/state\.json: cannot write: folder does not exist]]
              @OUT@/missing/state.json
              -s synth/dining/scene.json -i edit/cut.json -o @OUT@/missing/state.json)
set(IBR_CLI_FIXTURES ibr_cli_data ibr_cli_synth)  # tests added below need no edit/

# --- ibr-layer, ibr-skin, ibr-view, ibr-info -i: layers, the hand and camera tools, skins ----
# (docs/design.md §6.5, §6.6) on the edit states of edit/ (make-edit-fixtures.sh).
set(IBR_CLI_FIXTURES ibr_cli_data ibr_cli_synth ibr_cli_edit)
foreach(case list activate rename delete combine move rotate scale show_only dim anywhere list_json)
  ibr_cli_test(layer.${case} check-layer.sh $<TARGET_FILE:ibr-layer> $<TARGET_FILE:ibr-render>
               ${case})
endforeach()
foreach(case threshold scalpel scalpel_layers)
  ibr_cli_test(skin.${case} check-skin.sh $<TARGET_FILE:ibr-skin> $<TARGET_FILE:ibr-render>
               ${case})
endforeach()
foreach(case manage moves reset render anywhere list_json path)
  ibr_cli_test(view.${case} check-view.sh $<TARGET_FILE:ibr-view> $<TARGET_FILE:ibr-render>
               ${case})
endforeach()
# The options every tool shares: --stats, -q, -v; --json listings (docs/cli.md).
ibr_cli_test(conventions.stats check-conventions.sh stats $<TARGET_FILE:ibr-paste>
             $<TARGET_FILE:ibr-layer> $<TARGET_FILE:ibr-view> $<TARGET_FILE:ibr-import>
             $<TARGET_FILE:ibr-skin>)
ibr_cli_test(conventions.json check-conventions.sh json $<TARGET_FILE:ibr-synth>
             $<TARGET_FILE:ibr-scene>)
foreach(mode state_text state_json state_sheet)
  ibr_cli_test(info.${mode} check-info.sh $<TARGET_FILE:ibr-info> ${mode})
endforeach()

# ibr_cli_layer_error(NAME CODE REGEX ARGS...): ibr-layer -s synth/dining/scene.json
# -o @OUT@/state.json ARGS... (options, then the subcommand) fails with CODE and writes no
# state (see ibr_cli_error); likewise ibr_cli_skin_error and ibr_cli_view_error.
function(ibr_cli_layer_error name code regex)
  ibr_cli_error(layer.${name} ibr-layer ${code} "${regex}" @OUT@/state.json
                -s synth/dining/scene.json -o @OUT@/state.json ${ARGN})
endfunction()
function(ibr_cli_skin_error name code regex)
  ibr_cli_error(skin.${name} ibr-skin ${code} "${regex}" @OUT@/state.json
                -s synth/dining/scene.json -o @OUT@/state.json ${ARGN})
endfunction()
function(ibr_cli_view_error name code regex)
  ibr_cli_error(view.${name} ibr-view ${code} "${regex}" @OUT@/state.json
                -s synth/dining/scene.json -o @OUT@/state.json ${ARGN})
endfunction()
ibr_cli_layer_error(error.unknown_name 1 [[no layer "dishes" \(layers 0\.\.1\)]]
                    -i edit/paste.json activate dishes)
ibr_cli_layer_error(error.out_of_range 1 [[layer 2 out of range \(0\.\.1\)]]
                    -i edit/paste.json activate 2)
ibr_cli_layer_error(error.delete_only 1 [[cannot delete the only layer]] delete 0)
ibr_cli_layer_error(error.rename_taken 1 [[a layer named "plates" exists already]]
                    -i edit/paste.json rename 0 plates)
ibr_cli_layer_error(error.combine_twice 1 [[layer 0 is given twice]]
                    -i edit/paste.json combine 0 layer0)
ibr_cli_layer_error(error.other_scene 1
                    [[edit/teapot\.json: scenes\[0\]: the state was made from scene synth/teapot/scene\.json]]
                    -i edit/teapot.json activate 0)
ibr_cli_layer_error(usage.combine_one 2 [[layers: At least 2 required but received 1]]
                    -i edit/paste.json combine 1)
ibr_cli_layer_error(usage.move_nothing 2 [[move needs --translate and/or --rotate]]
                    -i edit/paste.json move)
ibr_cli_layer_error(usage.rotate_axis 2 [[--rotate expects x\|y\|z,DEG, got "w,30"]]
                    move --rotate w,30)
ibr_cli_layer_error(usage.bad_pivot 2 [[--pivot expects centroid, eye or x,y,z]]
                    move --rotate y,30 --pivot middle)
ibr_cli_layer_error(usage.scale_zero 2 [[factor: must be a finite number > 0]] scale 0)
ibr_cli_error(layer.usage.no_output ibr-layer 2 [[-o/--output is required]] -
              -s synth/dining/scene.json -i edit/paste.json activate 0)

ibr_cli_skin_error(usage.no_option 2 [[give --threshold or --scalpel]])
ibr_cli_skin_error(usage.threshold_zero 2 [[--threshold must be in \(0, 1.]] --threshold 0)
ibr_cli_skin_error(usage.threshold_above_one 2 [[--threshold must be in \(0, 1.]]
                   --threshold 1.5)
ibr_cli_skin_error(usage.scalpel_one_point 2 [[--scalpel: needs at least 2 points, got 1]]
                   --scalpel 10,60)
ibr_cli_skin_error(error.scalpel_outside 1 [[--scalpel lies outside the 160x120 display view "main"]]
                   --scalpel 1000,1000$<SEMICOLON>2000,2000)

ibr_cli_view_error(error.unknown_view 1 [[no display view "side" \(views: main\)]]
                   --view side pan 1,2)
ibr_cli_view_error(error.add_existing 1 [[a display view named "main" exists already]]
                   add main --from main)
ibr_cli_view_error(error.remove_only 1 [[cannot remove the only display view]] remove main)
ibr_cli_view_error(error.add_empty_name 1 [[a display view name must not be empty]]
                   add @EMPTY@ --from main)
ibr_cli_view_error(error.add_digit_name 1 [[display view name "7" is all digits]] add 7 --from main)
ibr_cli_view_error(error.remove_empty 1 [[remove: give a display view name or index]] remove @EMPTY@)
ibr_cli_view_error(error.activate_empty 1 [[activate: give a display view name or index]]
                   activate @EMPTY@)
ibr_cli_view_error(error.index_out_of_range 1
                   [[display view 3 out of range \(views 0\.\.0: main\)]] --view 3 pan 1,2)
# The eye of "main" (ref0's) exactly as the state stores it, 1.8499999999999999 (one ulp below
# 1.85; "look-at 0,1.75,1.85", the eye as "ibr-view list" prints it, is not refused).
ibr_cli_view_error(error.look_at_eye 1 [[look-at: the target is the eye]]
                   look-at 0,1.75,1.8499999999999999)
ibr_cli_view_error(usage.add_neither 2 [[add needs exactly one of --camera, --from]] add side)
ibr_cli_view_error(usage.add_both 2 [[add needs exactly one of --camera, --from]]
                   add side --from main --camera synth/cam/ok.json)
ibr_cli_view_error(usage.pan_one_number 2 [[pan: "1" is not 2 comma-separated numbers]] pan 1)
ibr_cli_view_error(usage.look_at_two_numbers 2 [[look-at: "1,2" is not 3 comma-separated numbers]]
                   look-at 1,2)

ibr_cli_error(info.state_error.other_scene ibr-info 1
              [[edit/teapot\.json: scenes\[0\]: the state was made from scene synth/teapot/scene\.json]]
              @OUT@/sheet.png -s synth/dining/scene.json -i edit/teapot.json --sheet @OUT@/sheet.png)

# Regressions: no state that no tool can read back; names that would read as indices.
ibr_cli_layer_error(usage.scale_nan 2 [[factor: must be a finite number > 0]] scale nan)
ibr_cli_error(paste.error.digit_name ibr-paste 1 [[layer name "5" is all digits]] @OUT@/out.json
              -s synth/dining/scene.json -i edit/copy.json --name 5 -o @OUT@/out.json)

# --- ibr-import: scenes and edited scenes as new layers (thesis §5.10-5.11, docs/design.md §6.7) ---
# The fixture writes an edited teapot state and states whose imported scene moved away or
# changed into import/ (make-import-fixtures.sh).
add_test(NAME cli.import.fixture.data
         COMMAND ${IBR_BASH} ${IBR_CLI_SCRIPTS}/make-import-fixtures.sh $<TARGET_FILE:ibr-import>
                 $<TARGET_FILE:ibr-cut> $<TARGET_FILE:ibr-paste> $<TARGET_FILE:ibr-layer> import
         WORKING_DIRECTORY ${IBR_CLI_DATA})
set_tests_properties(cli.import.fixture.data PROPERTIES FIXTURES_SETUP ibr_cli_import
                     FIXTURES_REQUIRED "ibr_cli_data;ibr_cli_synth" TIMEOUT 300 LABELS cli)
set(IBR_CLI_FIXTURES ibr_cli_data ibr_cli_synth ibr_cli_edit ibr_cli_import)

foreach(case basic roundtrip twice economy moved_together edited world_transform units view_exact
             deterministic inputs_unchanged)
  ibr_cli_test(import.${case} check-import.sh $<TARGET_FILE:ibr-import> $<TARGET_FILE:ibr-layer>
               $<TARGET_FILE:ibr-render> $<TARGET_FILE:ibr-info> ${case})
endforeach()

# ibr_cli_import_error(NAME CODE REGEX ARGS...): ibr-import -s synth/dining/scene.json ARGS...
# -o @OUT@/state.json fails with CODE and writes no state (see ibr_cli_error).
function(ibr_cli_import_error name code regex)
  ibr_cli_error(import.${name} ibr-import ${code} "${regex}" @OUT@/state.json
                -s synth/dining/scene.json ${ARGN} -o @OUT@/state.json)
endfunction()
set(IBR_CLI_IDENTITY 1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1)
# Usage errors (exit 2).
ibr_cli_import_error(usage.no_from 2 [[--from is required]])
ibr_cli_import_error(usage.transform_15_numbers 2
                     [[--transform: "1,0,0,0,0,1,0,0,0,0,1,0,0,0,0" is not 16 .*numbers]]
                     --from synth/teapot/scene.json --transform 1,0,0,0,0,1,0,0,0,0,1,0,0,0,0)
ibr_cli_import_error(usage.transform_15_numbers_spaces 2
                     [[--transform: "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0" is not 16 numbers]]
                     --from synth/teapot/scene.json --transform "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0")
ibr_cli_import_error(usage.transform_17_numbers 2 [[--transform: ".*" is not 16 numbers]]
                     --from synth/teapot/scene.json --transform ${IBR_CLI_IDENTITY},1)
ibr_cli_import_error(usage.transform_and_place 2 [[give --place or --transform, not both]]
                     --from synth/teapot/scene.json --transform ${IBR_CLI_IDENTITY} --place world)
ibr_cli_import_error(usage.bad_place 2 [[--place: side not in \{view,world\}]]
                     --from synth/teapot/scene.json --place side)
ibr_cli_import_error(usage.two_stdin 2 [[-i and --from-state cannot both read standard input]]
                     -i - --from synth/teapot/scene.json --from-state -)
ibr_cli_error(import.usage.no_output ibr-import 2 [[--output is required]] -
              -s synth/dining/scene.json --from synth/teapot/scene.json)
# Failures (exit 1).
ibr_cli_import_error(usage.transform_singular 2 [[--transform: the transform is singular]]
                     --from synth/teapot/scene.json --transform 1,0,0,0,0,1,0,0,0,0,0,0,0,0,0,1)
ibr_cli_import_error(usage.transform_not_affine 2 [[--transform: the transform is not affine]]
                     --from synth/teapot/scene.json --transform 1,0,0,0,0,1,0,0,0,0,1,0,0,0,1,1)
ibr_cli_import_error(error.no_such_from 1 [[synth/nope\.json: no such file]]
                     --from synth/nope.json)
ibr_cli_import_error(error.no_such_from_state 1 [[import/nope\.json: no such file]]
                     --from synth/teapot/scene.json --from-state import/nope.json)
ibr_cli_import_error(error.from_state_other_scene 1
                     [[edit/paste\.json: scenes\[0\]: the state was made from scene synth/dining/scene\.json, not from synth/teapot/scene\.json]]
                     --from synth/teapot/scene.json --from-state edit/paste.json)
ibr_cli_import_error(error.other_scene 1
                     [[edit/teapot\.json: scenes\[0\]: the state was made from scene synth/teapot/scene\.json]]
                     -i edit/teapot.json --from synth/teapot/scene.json)
ibr_cli_import_error(error.name_taken 1 [[a layer named "layer0" exists already]]
                     --from synth/teapot/scene.json --name layer0)
ibr_cli_import_error(error.digit_name 1 [[layer name "5" is all digits]]
                     --from synth/teapot/scene.json --name 5)
ibr_cli_import_error(error.unknown_view 1 [[no display view "side" \(views: main\)]]
                     --from synth/teapot/scene.json --view side)
ibr_cli_import_error(error.unknown_units 1
                     [[import/yards/scene\.json: units "yd" cannot be converted to "m" .*--transform]]
                     --from import/yards/scene.json)
ibr_cli_import_error(error.unknown_units_world 1 [[units "yd" cannot be converted to "m"]]
                     --from import/yards/scene.json --place world)
ibr_cli_error(import.error.output_folder_missing ibr-import 1
              [[@OUT@/missing/state\.json: cannot write: folder does not exist]]
              @OUT@/missing/state.json
              -s synth/dining/scene.json --from synth/teapot/scene.json -o @OUT@/missing/state.json)
# (The tests run as root, where a folder's permissions do not stop a write: a "folder" that is
# a file stands for an unwritable one.)
ibr_cli_error(import.error.output_folder_is_file ibr-import 1
              [[edit/paste\.json/state\.json: cannot write: folder does not exist]] -
              -s synth/dining/scene.json --from synth/teapot/scene.json -o edit/paste.json/state.json)
ibr_cli_error(import.error.output_is_folder ibr-import 1 [[synth/folder\.png: cannot write: is a folder]] -
              -s synth/dining/scene.json --from synth/teapot/scene.json -o synth/folder.png)
# A state whose imported scene moved away, or whose depth file changed since the import, is
# refused by every tool that reads it, naming the scene.
ibr_cli_import_error(error.imported_scene_missing 1
                     [[import/moved/state\.json: scenes\[1\]: imported scene: import/moved/teapot/scene\.json: .*no such file]]
                     -i import/moved/state.json --from synth/teapot/scene.json)
ibr_cli_error(import.error.render_imported_scene_missing ibr-render 1
              [[import/moved/state\.json: scenes\[1\]: imported scene: import/moved/teapot/scene\.json: .*no such file]]
              @OUT@/out.png -s synth/dining/scene.json -i import/moved/state.json -o @OUT@/out.png)
ibr_cli_error(import.error.info_imported_scene_missing ibr-info 1
              [[import/moved/state\.json: scenes\[1\]: imported scene: import/moved/teapot/scene\.json: .*no such file]]
              - -s synth/dining/scene.json -i import/moved/state.json)
ibr_cli_import_error(error.imported_scene_changed 1
                     [[import/changed/state\.json: scenes\[1\]: imported scene import/changed/teapot/scene\.json has changed since the import: component "ref0": depth file import/changed/teapot/ref0_depth\.exr changed \(]]
                     -i import/changed/state.json --from synth/teapot/scene.json)
ibr_cli_error(import.error.render_imported_scene_changed ibr-render 1
              [[import/changed/state\.json: scenes\[1\]: imported scene import/changed/teapot/scene\.json has changed since the import]]
              @OUT@/out.png -s synth/dining/scene.json -i import/changed/state.json -o @OUT@/out.png)
ibr_cli_error(import.error.layer_imported_scene_changed ibr-layer 1
              [[import/changed/state\.json: scenes\[1\]: imported scene import/changed/teapot/scene\.json has changed since the import]]
              @OUT@/state.json -s synth/dining/scene.json -i import/changed/state.json
              -o @OUT@/state.json activate 0)

# --- ibr-fill: what a removal revealed (docs/design.md §6.11; cli/check-fill.sh makes its own
# 3-reference room) -------------------------------------------------------------------------
foreach(case basic deterministic layer twice export)
  ibr_cli_test(fill.${case} check-fill.sh $<TARGET_FILE:ibr-synth> $<TARGET_FILE:ibr-cut>
               $<TARGET_FILE:ibr-fill> $<TARGET_FILE:ibr-layer> $<TARGET_FILE:ibr-render>
               $<TARGET_FILE:ibr-info> $<TARGET_FILE:ibr-export> $<TARGET_FILE:ibr-paint>
               $<TARGET_FILE:ibr-relight> ${case})
endforeach()
ibr_cli_error(fill.error.nothing_removed ibr-fill 1
              [[nothing to fill: no reference pixel was removed \(cut or delete first\)]]
              @OUT@/state.json -s synth/dining/scene.json -o @OUT@/state.json)
ibr_cli_error(fill.error.empty_clipboard ibr-fill 1
              [[nothing to fill: the clipboard holds no removed pixel with depth]]
              @OUT@/state.json -s synth/dining/scene.json --clipboard -o @OUT@/state.json)
ibr_cli_error(fill.error.digit_name ibr-fill 1 [[layer name "5" is all digits]]
              @OUT@/state.json -s synth/dining/scene.json --name 5 -o @OUT@/state.json)
ibr_cli_error(fill.usage.patch_even ibr-fill 2 [[--patch must be odd, from 3 to 31]]
              @OUT@/state.json -s synth/dining/scene.json --patch 4 -o @OUT@/state.json)
ibr_cli_error(fill.usage.no_output ibr-fill 2 [[--output is required]] -
              -s synth/dining/scene.json)

# --- ibr-paint, ibr-relight: paint and light committed to reference pixels (thesis §6.2-6.3,
# docs/design.md §6.8-6.9) on synth/teapot. The fixture writes a state with the display views main,
# side and small, their unpainted renders, a selection PNG and broken --ops files into paint/.
add_test(NAME cli.paint.fixture.data
         COMMAND ${IBR_BASH} ${IBR_CLI_SCRIPTS}/make-paint-fixtures.sh $<TARGET_FILE:ibr-view>
                 $<TARGET_FILE:ibr-render> $<TARGET_FILE:ibr-cut> paint
         WORKING_DIRECTORY ${IBR_CLI_DATA})
set_tests_properties(cli.paint.fixture.data PROPERTIES FIXTURES_SETUP ibr_cli_paint
                     FIXTURES_REQUIRED "ibr_cli_data;ibr_cli_synth" TIMEOUT 300 LABELS cli)
set(IBR_CLI_FIXTURES ibr_cli_data ibr_cli_synth ibr_cli_paint)

foreach(case holds erase_restores eraser_ops ops_and_cmdline bucket whole deterministic inputs_unchanged
             stats)
  ibr_cli_test(paint.${case} check-paint.sh $<TARGET_FILE:ibr-paint> $<TARGET_FILE:ibr-relight>
               $<TARGET_FILE:ibr-render> $<TARGET_FILE:ibr-info> ${case})
endforeach()
foreach(case add_subtract formula save_normals)
  ibr_cli_test(relight.${case} check-paint.sh $<TARGET_FILE:ibr-paint> $<TARGET_FILE:ibr-relight>
               $<TARGET_FILE:ibr-render> $<TARGET_FILE:ibr-info> relight_${case})
endforeach()

# ibr_cli_paint_error(NAME CODE REGEX ARGS...): ibr-paint -s synth/teapot/scene.json
# -i paint/views.json ARGS... -o @OUT@/state.json fails with CODE and writes no state (see
# ibr_cli_error); likewise ibr_cli_relight_error for ibr-relight. (A "#" starts a CMake comment:
# colors are quoted.)
function(ibr_cli_paint_error name code regex)
  ibr_cli_error(paint.${name} ibr-paint ${code} "${regex}" @OUT@/state.json
                -s synth/teapot/scene.json -i paint/views.json ${ARGN} -o @OUT@/state.json)
endfunction()
function(ibr_cli_relight_error name code regex)
  ibr_cli_error(relight.${name} ibr-relight ${code} "${regex}" @OUT@/state.json
                -s synth/teapot/scene.json -i paint/views.json ${ARGN} -o @OUT@/state.json)
endfunction()
set(IBR_CLI_BOX 60,55,100,80)
# Usage errors (exit 2), found before any file is read.
ibr_cli_paint_error(usage.whole_ops 2 [[--whole paints one color: not with --ops]]
                    --whole --ops paint/ops.json)
ibr_cli_paint_error(usage.no_drawing 2
                    [[give drawing operations \(--stroke, --line, --box, .*--ops\) or --erase-paint with a selection]])
ibr_cli_paint_error(usage.erase_with_stroke 2 [[--erase-paint takes a selection, not drawing operations]]
                    --erase-paint --stroke 70,60)
ibr_cli_paint_error(usage.erase_with_ops 2 [[--erase-paint takes a selection, not drawing operations]]
                    --erase-paint --box ${IBR_CLI_BOX} --ops paint/ops/bad_brush.json)
ibr_cli_paint_error(usage.erase_without_selection 2
                    [[--erase-paint needs a selection: --box, --ellipse, --polygon, --mask or --scissors]]
                    --erase-paint)
ibr_cli_paint_error(usage.scissors_without_erase 2 [[--scissors selects for --erase-paint]]
                    --scissors 40,40$<SEMICOLON>100,90)
ibr_cli_paint_error(usage.mask_and_stencil 2 [[give --mask or --stencil, not both]]
                    --mask paint/box.png --stencil paint/box.png)
# Several malformed operations: the first is the error, alone on its line.
ibr_cli_paint_error(usage.two_bad_shapes 2
                    [[: error: --stroke: "1,2.3": expected "x,y.x,y.\.\.\."( \(see ibr-paint --help\))?$]]
                    --stroke 1,2$<SEMICOLON>3 --box 1,2,3)
ibr_cli_paint_error(usage.stroke_bad_point 2 [[--stroke: "1,2.3": expected "x,y.x,y.\.\.\."]]
                    --stroke 1,2$<SEMICOLON>3)
ibr_cli_paint_error(usage.box_three_numbers 2 [[--box: "1,2,3" is not 4 comma-separated numbers]]
                    --box 1,2,3)
ibr_cli_paint_error(usage.erase_zero_radius 2 [[--ellipse: radii must be positive]]
                    --erase-paint --ellipse 80,65,0,10)
ibr_cli_paint_error(usage.zero_radius 2 [[--ellipse: radii must be positive]]
                    --ellipse 80,60,0,5)
ibr_cli_paint_error(usage.save_canvas_with_erase 2 [[--save-canvas goes with drawing]]
                    --erase-paint --box ${IBR_CLI_BOX} --save-canvas @OUT@/canvas.png)
ibr_cli_error(paint.usage.two_stdin ibr-paint 2 [[-i and --ops cannot both read standard input]]
              @OUT@/state.json -s synth/teapot/scene.json -i - --ops - -o @OUT@/state.json)
ibr_cli_paint_error(error.box_outside 1 [[--box lies outside the 160x120 display view "main"]]
                    --box 1000,1000,2000,2000)
ibr_cli_paint_error(usage.save_canvas_format 2 [[--save-canvas must end in \.png]]
                    --box ${IBR_CLI_BOX} --save-canvas @OUT@/canvas.jpg)
ibr_cli_paint_error(usage.tolerance_zero 2 [[--tolerance: must be a finite number > 0]]
                    --box ${IBR_CLI_BOX} --tolerance 0)
ibr_cli_paint_error(usage.unknown_flag 2 [[not expected: --bogus]] --box ${IBR_CLI_BOX} --bogus)
ibr_cli_error(paint.usage.no_output ibr-paint 2 [[--output is required]] -
              -s synth/teapot/scene.json --box ${IBR_CLI_BOX})
# Bad values (exit 1), as in an ops file.
ibr_cli_paint_error(usage.color_name 2
                    [[--color: "blue" is not a color: expected "#rrggbb" \(sRGB.*\) or "r,g,b" \(linear]]
                    --box ${IBR_CLI_BOX} --color blue)
ibr_cli_paint_error(usage.color_short_hex 2 [[--color: "#12345" is not a color]]
                    --box ${IBR_CLI_BOX} --color "#12345")
ibr_cli_paint_error(usage.color_above_one 2
                    [[--color: "255,0,0": components are linear 0\.\.1. did you mean 1,0,0 \(linear\) or #ff0000 \(sRGB\)\?]]
                    --box ${IBR_CLI_BOX} --color 255,0,0)
ibr_cli_paint_error(usage.color_negative 2 [[--color: "1,-1,0" is not a color]]
                    --box ${IBR_CLI_BOX} --color 1,-1,0)
# (No "]" in a regex here: an unbalanced bracket stops CMake from splitting the list of args.)
ibr_cli_paint_error(usage.brush_zero 2 [[--brush must be in \(0, 4096. pixels]]
                    --stroke 70,60 --brush 0)
ibr_cli_paint_error(usage.brush_negative 2 [[--brush must be in \(0, 4096. pixels]]
                    --stroke 70,60 --brush -3)
ibr_cli_paint_error(usage.brush_too_large 2 [[--brush must be in \(0, 4096. pixels]]
                    --stroke 70,60 --brush 5000)
ibr_cli_paint_error(usage.bucket_tolerance 2 [[--bucket-tolerance must be in .0, 1.]]
                    --bucket 80,65 --bucket-tolerance 2)
ibr_cli_paint_error(error.bucket_outside 1 [[--bucket lies outside the 160x120 display view "main"]]
                    --bucket 500,500)
ibr_cli_paint_error(error.eyedrop_outside 1 [[--eyedrop lies outside the 160x120 display view "main"]]
                    --eyedrop 500,500 --stroke 70,60)
ibr_cli_paint_error(error.ops_syntax 1 [[paint/ops/syntax\.json:2:[0-9]+: syntax error]]
                    --ops paint/ops/syntax.json)
ibr_cli_paint_error(error.ops_truncated 1 [[paint/ops/truncated\.json:2:[0-9]+: syntax error]]
                    --ops paint/ops/truncated.json)
ibr_cli_paint_error(error.ops_bad_brush 1 [[paint/ops/bad_brush\.json: \[1\]\.brush: must be > 0, got -1]]
                    --ops paint/ops/bad_brush.json)
ibr_cli_paint_error(error.ops_unknown_op 1
                    [[paint/ops/unknown_op\.json: \[1\]\.op: unknown op "spray" \(expected stroke, line, .*\)]]
                    --ops paint/ops/unknown_op.json)
ibr_cli_paint_error(error.ops_unknown_field 1 [[paint/ops/unknown_field\.json: \[0\]: unknown field "colour"]]
                    --ops paint/ops/unknown_field.json)
ibr_cli_paint_error(error.ops_line_one_point 1
                    [[paint/ops/line_one_point\.json: \[0\]\.points: a line needs exactly 2 points, got 1]]
                    --ops paint/ops/line_one_point.json)
ibr_cli_paint_error(error.ops_bad_color 1 [[paint/ops/bad_color\.json: \[0\]\.color: "red" is not a color]]
                    --ops paint/ops/bad_color.json)
ibr_cli_paint_error(error.ops_zero_radius 1
                    [[paint/ops/zero_radius\.json: \[0\]\.ellipse: the radii rx, ry must be > 0]]
                    --ops paint/ops/zero_radius.json)
ibr_cli_paint_error(error.no_such_ops 1 [[paint/ops/nope\.json: no such file]] --ops paint/ops/nope.json)
ibr_cli_paint_error(error.erase_box_outside 1 [[--box lies outside the 160x120 display view "main"]]
                    --erase-paint --box 1000,1000,2000,2000)
ibr_cli_paint_error(error.unknown_view 1 [[no display view "top" \(views: main, side, small\)]]
                    --view top --box ${IBR_CLI_BOX})
ibr_cli_paint_error(error.mask_wrong_size 1
                    [[paint/box\.png: mask is 160x120, the display view is 80x60]]
                    --view small --mask paint/box.png)
ibr_cli_paint_error(error.no_such_mask 1 [[paint/nope\.png: no such file]] --mask paint/nope.png)
ibr_cli_paint_error(error.canvas_folder_missing 1
                    [[@OUT@/missing/canvas\.png: cannot write: folder does not exist]]
                    --box ${IBR_CLI_BOX} --save-canvas @OUT@/missing/canvas.png)
ibr_cli_error(paint.error.other_scene ibr-paint 1
              [[paint/views\.json: scenes\[0\]: the state was made from scene synth/teapot/scene\.json, not from synth/dining/scene\.json]]
              @OUT@/state.json -s synth/dining/scene.json -i paint/views.json --box ${IBR_CLI_BOX}
              -o @OUT@/state.json)
ibr_cli_error(paint.error.output_folder_missing ibr-paint 1
              [[@OUT@/missing/state\.json: cannot write: folder does not exist]]
              @OUT@/missing/state.json
              -s synth/teapot/scene.json --box ${IBR_CLI_BOX} -o @OUT@/missing/state.json)

ibr_cli_relight_error(usage.add_and_subtract 2 [[give --add or --subtract]]
                      --add --subtract --direction 0,1,0 --box ${IBR_CLI_BOX})
ibr_cli_relight_error(usage.neither_add_nor_subtract 2 [[give --add or --subtract]]
                      --direction 0,1,0 --box ${IBR_CLI_BOX})
ibr_cli_relight_error(usage.no_direction 2 [[give --direction-from x,y or --direction dx,dy,dz]]
                      --add --box ${IBR_CLI_BOX})
ibr_cli_relight_error(usage.both_directions 2 [[give --direction-from x,y or --direction dx,dy,dz]]
                      --add --direction 0,1,0 --direction-from 80,60 --box ${IBR_CLI_BOX})
ibr_cli_relight_error(usage.no_region 2
                      [[give --stroke or a selection \(--box, --ellipse, --polygon, --mask, --scissors\)]]
                      --add --direction 0,1,0)
ibr_cli_relight_error(usage.stroke_and_selection 2 [[give --stroke or a selection]]
                      --add --direction 0,1,0 --stroke 80,60 --box ${IBR_CLI_BOX})
ibr_cli_relight_error(usage.direction_two_numbers 2 [[--direction: "0,1" is not 3 comma-separated numbers]]
                      --add --direction 0,1 --box ${IBR_CLI_BOX})
ibr_cli_relight_error(usage.save_normals_format 2 [[--save-normals must end in \.exr]]
                      --add --direction 0,1,0 --box ${IBR_CLI_BOX} --save-normals @OUT@/normals.png)
ibr_cli_error(relight.usage.no_output ibr-relight 2 [[--output is required]] -
              -s synth/teapot/scene.json --add --direction 0,1,0 --box ${IBR_CLI_BOX})
ibr_cli_relight_error(error.direction_from_hole 1 [[--direction-from 159,5 is a hole: no surface there]]
                      --view side --add --direction-from 159,5 --box ${IBR_CLI_BOX})
ibr_cli_relight_error(error.direction_from_outside 1 [[--direction-from 500,5 lies outside the 160x120 display view "main"]]
                      --add --direction-from 500,5 --box ${IBR_CLI_BOX})
ibr_cli_relight_error(usage.direction_zero 2 [[--direction must be a nonzero, finite vector]]
                      --add --direction 0,0,0 --box ${IBR_CLI_BOX})
ibr_cli_relight_error(usage.brightness_negative 2 [[--brightness must be >= 0]]
                      --add --direction 0,1,0 --box ${IBR_CLI_BOX} --brightness -0.5)
ibr_cli_relight_error(usage.specular_negative 2 [[--specular must be >= 0]]
                      --add --direction 0,1,0 --box ${IBR_CLI_BOX} --specular -1)
ibr_cli_relight_error(usage.light_color 2 [[--light-color: "#12345" is not a color]]
                      --add --direction 0,1,0 --box ${IBR_CLI_BOX} --light-color "#12345")
ibr_cli_relight_error(usage.brush_zero 2 [[--brush must be in \(0, 4096. pixels]]
                      --add --direction 0,1,0 --stroke 80,60 --brush 0)
ibr_cli_relight_error(usage.brush_negative 2 [[--brush must be in \(0, 4096. pixels]]
                      --add --direction 0,1,0 --stroke 80,60 --brush -3)
ibr_cli_relight_error(usage.normal_threshold_zero 2 [[--normal-threshold must be > 0]]
                      --add --direction 0,1,0 --box ${IBR_CLI_BOX} --normal-threshold 0)
ibr_cli_relight_error(error.stroke_outside 1 [[--stroke lies outside the 160x120 display view "main"]]
                      --add --direction 0,1,0 --stroke 1000,1000)
ibr_cli_relight_error(error.box_outside 1 [[--box lies outside the 160x120 display view "main"]]
                      --add --direction 0,1,0 --box 1000,1000,2000,2000)
ibr_cli_relight_error(error.normals_folder_missing 1
                      [[@OUT@/missing/normals\.exr: cannot write: folder does not exist]]
                      --add --direction 0,1,0 --box ${IBR_CLI_BOX} --save-normals @OUT@/missing/normals.exr)
ibr_cli_error(relight.error.output_folder_missing ibr-relight 1
              [[@OUT@/missing/state\.json: cannot write: folder does not exist]]
              @OUT@/missing/state.json
              -s synth/teapot/scene.json --add --direction 0,1,0 --box ${IBR_CLI_BOX}
              -o @OUT@/missing/state.json)

# --- faults: an interrupted or failing write never damages the previous output and leaves no
# temporary file (SIGKILL at increasing delays and in the write, SIGTERM/SIGHUP, ulimit -f, an
# output under /proc or under a file), for states, PNG and EXR renders and manifests. The
# fixture writes a 512x512 dining room, a ~10 MB painted state and the previous outputs into
# faults/ (check-faults.sh fixture).
set(IBR_CLI_FAULT_TOOLS $<TARGET_FILE:ibr-synth> $<TARGET_FILE:ibr-paint> $<TARGET_FILE:ibr-cut>
    $<TARGET_FILE:ibr-layer> $<TARGET_FILE:ibr-import> $<TARGET_FILE:ibr-render>
    $<TARGET_FILE:ibr-scene>)
add_test(NAME cli.faults.fixture.data
         COMMAND ${IBR_BASH} ${IBR_CLI_SCRIPTS}/check-faults.sh ${IBR_CLI_FAULT_TOOLS} fixture
         WORKING_DIRECTORY ${IBR_CLI_DATA})
set_tests_properties(cli.faults.fixture.data PROPERTIES FIXTURES_SETUP ibr_cli_faults
                     FIXTURES_REQUIRED ibr_cli_data TIMEOUT 600 LABELS cli)
set(IBR_CLI_FIXTURES ibr_cli_data ibr_cli_faults)
foreach(fault kill fsize unwritable)
  foreach(what cut layer import render_png render_exr scene)
    ibr_cli_test(faults.${fault}.${what} check-faults.sh ${IBR_CLI_FAULT_TOOLS} ${fault}_${what})
    if(fault STREQUAL kill)
      set_tests_properties(cli.faults.${fault}.${what} PROPERTIES TIMEOUT 600)
    endif()
  endforeach()
endforeach()

# --- examples: every examples/*/Makefile, run twice into one OUT (once; after make clean with
# -j4 and one thread in llvmpipe and OpenEXR): identical bytes, up to date, inputs unchanged,
# nothing written elsewhere (check-examples.sh). Label "examples".
find_program(IBR_MAKE make)
if(IBR_MAKE)
  file(GLOB ibr_example_makefiles CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/*/Makefile)
  set(IBR_CLI_FIXTURES ibr_cli_data)
  foreach(makefile IN LISTS ibr_example_makefiles)
    get_filename_component(example_dir ${makefile} DIRECTORY)
    get_filename_component(example ${example_dir} NAME)
    ibr_cli_test(examples.${example} check-examples.sh ${IBR_MAKE} $<TARGET_FILE_DIR:ibr-render>
                 $<TARGET_FILE_DIR:make-analytic-scene> ${PROJECT_SOURCE_DIR}/examples ${example})
    set_tests_properties(cli.examples.${example} PROPERTIES TIMEOUT 900 LABELS "cli;examples")
  endforeach()
else()
  message(WARNING "make not found: the example tests (cli.examples.*) are not added")
endif()

# --- the OpenGL backends: ibr-info --gl, --gl and IBR_GL give the same bytes (check-gl.sh) ---
set(IBR_CLI_FIXTURES ibr_cli_data ibr_cli_synth)
ibr_cli_test(gl.info check-gl.sh info $<TARGET_FILE:ibr-info>)
foreach(mode line triangle)
  ibr_cli_test(gl.render.${mode} check-gl.sh render $<TARGET_FILE:ibr-render> ${mode})
endforeach()
ibr_cli_test(gl.synth check-gl.sh synth $<TARGET_FILE:ibr-synth> $<TARGET_FILE:ibr-info>)
foreach(tool ibr-render ibr-synth ibr-cut ibr-skin ibr-paint ibr-relight ibr-fill ibr-export)
  string(REPLACE "ibr-" "" short ${tool})
  ibr_cli_error(${short}.usage.gl_bogus ${tool} 2
                [[--gl: 'vulkan' is not an OpenGL backend \(auto, osmesa or egl\)]] - --gl vulkan)
endforeach()
ibr_cli_error(info.usage.gl_bogus ibr-info 2
              [[--gl: 'vulkan' is not an OpenGL backend \(auto, osmesa or egl\)]] - --gl vulkan)
ibr_cli_error(render.error.ibr_gl_bogus ibr-render 1
              [[IBR_GL: 'bogus' is not an OpenGL backend \(auto, osmesa or egl\)]] @OUT@/out.png
              -s synth/dining/scene.json --mode triangle -o @OUT@/out.png)
set_tests_properties(cli.render.error.ibr_gl_bogus PROPERTIES ENVIRONMENT IBR_GL=bogus)

# --- --references: reference selection (docs/design.md §7.2) -------------------------------------
foreach(case render cut edits)
  ibr_cli_test(references.${case} check-references.sh $<TARGET_FILE_DIR:ibr-render> ${case})
endforeach()
ibr_cli_render_error(usage.references_zero 2 [[--references 0: expects auto, all, a count]]
                     @OUT@/out.png --references 0 -o @OUT@/out.png)
ibr_cli_render_error(usage.references_empty_name 2 [[--references a,,b: an empty name]]
                     @OUT@/out.png --references a,,b -o @OUT@/out.png)
ibr_cli_render_error(error.references_unknown 1 [[--references: no component named "nope" \(components: ref0]]
                     @OUT@/out.png --references nope -o @OUT@/out.png)
ibr_cli_render_error(error.references_disabled 1 [["ref1" is not drawn]]
                     @OUT@/out.png --references ref1 --disable ref1 -o @OUT@/out.png)
ibr_cli_cut_error(usage.references_bad 2 [[--references x,: an empty name]] --box 1,1,9,9
                  --references x,)

# --- ibr-scene --pack: packed scenes read like their sources ----------------------------------
foreach(case render cut oiiotool)
  ibr_cli_test(pack.${case} check-pack.sh $<TARGET_FILE_DIR:ibr-render> ${case})
endforeach()
ibr_cli_error(scene.usage.pack_no_output ibr-scene 2 [[--pack needs -o/--output FOLDER]] -
              --pack synth/dining/scene.json)
ibr_cli_error(scene.usage.exact_depth_with_pack ibr-scene 2
              [[--exact-depth goes with a conversion]] @OUT@/p
              --pack synth/dining/scene.json --exact-depth -o @OUT@/p)
ibr_cli_error(scene.usage.stored_depth_without_pack ibr-scene 2 [[--stored-depth requires --pack]]
              - --check synth/dining/scene.json --stored-depth)
ibr_cli_error(scene.error.pack_missing_scene ibr-scene 1 [[nope/scene.json]] @OUT@/p
              --pack nope/scene.json -o @OUT@/p)
ibr_cli_error(scene.error.pack_invalid_scene ibr-scene 1 [[unsupported manifest version 2]] @OUT@/p
              --pack bad/version_2.json -o @OUT@/p)
ibr_cli_error(scene.error.pack_missing_color ibr-scene 1 [[color: .*nope.png: no such file]] @OUT@/p
              --pack bad/missing_color.json -o @OUT@/p)
ibr_cli_error(scene.error.pack_unreadable_component ibr-scene 1 [[truncated.png]] @OUT@/p
              --pack bad/truncated_png.json -o @OUT@/p)
ibr_cli_error(scene.error.pack_no_valid_depth ibr-scene 1 [[depth has no valid pixel]] @OUT@/p
              --pack bad/depth_all_invalid.json -o @OUT@/p)
ibr_cli_error(render.error.packed_size ibr-render 1
              [[synth/packed_cut/ref0.exr: size 1000 bytes, the manifest's packed_identity says]]
              @OUT@/x.png -s synth/packed_cut/scene.json -o @OUT@/x.png)
ibr_cli_error(scene.error.pack_output_not_empty ibr-scene 1
              [[synth/dining: exists and is not an empty folder]] - --pack synth/dining/scene.json
              -o synth/dining)

# --- ibr-render --path: camera paths in one process (check-path.sh) -------------------------
foreach(case shards resume progress nerfstudio)
  ibr_cli_test(path.${case} check-path.sh $<TARGET_FILE_DIR:ibr-render> ${case})
endforeach()
# examples/snakemake under snakemake (check-snakemake.sh; skipped without it).
ibr_cli_test(snakemake.pipeline check-snakemake.sh $<TARGET_FILE_DIR:ibr-render>
             ${PROJECT_SOURCE_DIR}/examples)
ibr_cli_error(info.usage.frames_without_sheet ibr-info 2 [[--frames goes with --sheet]] -
              --frames synth/dining/ref0.png)
ibr_cli_error(info.error.frame_missing ibr-info 1 [[synth/nope\.png: no such file]] @OUT@/s.png
              --sheet @OUT@/s.png --frames synth/dining/ref0.png synth/nope.png)
ibr_cli_error(info.usage.frames_with_scene ibr-info 2
              [[--frames makes a sheet of images only \(no -s, -i, --json\)]] @OUT@/s.png
              -s synth/dining/scene.json --sheet @OUT@/s.png --frames synth/dining/ref0.png)
ibr_cli_error(path.usage.progress_without_path ibr-render 2 [[--progress goes with --path]]
              @OUT@/r.png -s synth/dining/scene.json --progress json -o @OUT@/r.png)
ibr_cli_error(view.error.path_one_view ibr-view 1 [[interpolate: give at least 2 views]]
              @OUT@/p.json -s synth/dining/scene.json -o @OUT@/p.json path interpolate main
              --frames 4)
ibr_cli_error(export.usage.progress_for_ply ibr-export 2 [[--progress is for nerfstudio and colmap]]
              @OUT@/p.ply -s synth/dining/scene.json --format ply --progress json -o @OUT@/p.ply)
ibr_cli_error(path.error.bad_fov ibr-render 1 [[synth/cam/bad-path\.json: camera_path\[1\]\.fov: must be in \(0, 180\) degrees]]
              - -s synth/dining/scene.json --path synth/cam/bad-path.json
              -o @OUT@/f_%05d.png)
ibr_cli_error(path.usage.no_frame_number ibr-render 2
              [[-o @OUT@/f\.png: more than one frame needs a frame number in the name]] -
              -s synth/dining/scene.json --path synth/cam/path.json
              -o @OUT@/f.png)
ibr_cli_error(path.usage.shard_out_of_range ibr-render 2 [[--shard 5/4: I must be in 1\.\.4]] -
              -s synth/dining/scene.json --path synth/cam/path.json
              -o @OUT@/f_%05d.png --shard 5/4)
ibr_cli_error(render.usage.cache_not_a_folder ibr-render 2
              [[--cache synth/dining/scene\.json: not a folder]] @OUT@/x.png
              -s synth/dining/scene.json -o @OUT@/x.png --cache synth/dining/scene.json)
ibr_cli_error(render.usage.threads_out_of_range ibr-render 2
              [[--threads: Value 1025 not in range 0 to 1024]] @OUT@/x.png
              -s synth/dining/scene.json -o @OUT@/x.png --threads 1025)
ibr_cli_error(path.error.frames_out_of_range ibr-render 1
              [[--frames 1-9: the path has frames 0-1]] -
              -s synth/dining/scene.json --path synth/cam/path.json
              -o @OUT@/f_%05d.png --frames 1-9)
ibr_cli_error(path.usage.bad_pattern ibr-render 2 [[a '%' must begin a frame number]] -
              -s synth/dining/scene.json --path synth/cam/path.json
              -o @OUT@/f_%s.png)
ibr_cli_error(path.usage.pattern_space_padded ibr-render 2
              [[-o @OUT@/f_%5d\.png: a '%' must begin a frame number, %d or %0Nd]] -
              -s synth/dining/scene.json --path synth/cam/path.json -o @OUT@/f_%5d.png)
ibr_cli_error(path.usage.camera_with_path ibr-render 2 [[--camera: --path renders its own cameras]] -
              -s synth/dining/scene.json --path synth/cam/path.json
              --camera x.json -o @OUT@/f_%05d.png)

# --- the sky: depth no ray hit (check-sky.sh) ------------------------------------------------
ibr_cli_test(sky check-sky.sh $<TARGET_FILE_DIR:ibr-render> $<TARGET_FILE_DIR:make-analytic-scene>)

# --- ibr-export: datasets, models, point clouds, scenes (check-export.sh) ----------------------
set(IBR_CLI_FIXTURES ibr_cli_data ibr_cli_synth)
foreach(case nerfstudio ply colmap scene progress)
  ibr_cli_test(export.${case} check-export.sh $<TARGET_FILE_DIR:ibr-render>
               $<TARGET_FILE_DIR:image-psnr> ${case})
endforeach()
# Refused targets (nothing of the user's deleted) and exports at once (one whole wins).
foreach(case targets concurrent)
  ibr_cli_test(export.safety.${case} check-export-safety.sh $<TARGET_FILE_DIR:ibr-render> ${case})
endforeach()
ibr_cli_error(export.error.output_is_current_folder ibr-export 1
              [[\.: is the current folder or holds it. give a new folder]] -
              -s synth/dining/scene.json --format nerfstudio --force -o .)
ibr_cli_error(export.error.output_holds_input ibr-export 1
              [[synth: holds the input synth/dining/scene\.json. give a new folder]] -
              -s synth/dining/scene.json --format scene --force -o synth)
ibr_cli_error(export.usage.format_bogus ibr-export 2
              [[--format: obj not in \{nerfstudio,colmap,ply,scene\}]]
              @OUT@/ns -s synth/dining/scene.json --format obj -o @OUT@/ns)
ibr_cli_error(export.usage.depth_for_colmap ibr-export 2 [[--depth is for nerfstudio]]
              @OUT@/c -s synth/dining/scene.json --format colmap --depth exr -o @OUT@/c)
ibr_cli_error(export.usage.cameras_for_scene ibr-export 2 [[--cameras is for nerfstudio and colmap]]
              @OUT@/f -s synth/dining/scene.json --format scene --cameras views -o @OUT@/f)
ibr_cli_error(export.usage.force_for_ply ibr-export 2 [[--force is for the folder formats]]
              @OUT@/p.ply -s synth/dining/scene.json --format ply --force -o @OUT@/p.ply)
ibr_cli_error(export.error.scene_output_not_empty ibr-export 1
              [[synth/dining: exists and is not empty \(--force replaces it\)]] -
              -s synth/dining/scene.json --format scene -o synth/dining)
ibr_cli_error(view.usage.path_degrees_nan ibr-view 2 [[--degrees: nan is not a finite number]]
              @OUT@/p.json -s synth/dining/scene.json -o @OUT@/p.json path orbit --frames 4
              --degrees nan)
ibr_cli_error(view.usage.path_elevation_inf ibr-view 2 [[--elevation: inf is not a finite number]]
              @OUT@/p.json -s synth/dining/scene.json -o @OUT@/p.json path orbit --frames 4
              --elevation inf)
ibr_cli_error(relight.usage.brightness_overflow ibr-relight 2
              [[--brightness: 1e999 is not a finite number]] @OUT@/o.json
              -s synth/dining/scene.json --add --direction 0,1,0 --box 0,0,10,10
              --brightness 1e999 -o @OUT@/o.json)
ibr_cli_error(view.usage.path_sweep_with_degrees ibr-view 2
              [[--sweep goes without --degrees and --start]] @OUT@/p.json
              -s synth/dining/scene.json -o @OUT@/p.json path orbit --frames 4 --sweep -10,10
              --degrees 90)
ibr_cli_error(view.usage.path_up_zero ibr-view 2 [[--up must be a nonzero vector]] @OUT@/p.json
              -s synth/dining/scene.json -o @OUT@/p.json path orbit --frames 4 --up 0,0,0)
ibr_cli_error(view.usage.path_frames_zero ibr-view 2 [[--frames: Value 0 not in range]]
              @OUT@/p.json -s synth/dining/scene.json -o @OUT@/p.json path orbit --frames 0)
ibr_cli_error(view.usage.path_pivot_bad ibr-view 2 [[--pivot: "1,2" is not 3 comma-separated numbers or centroid]]
              @OUT@/p.json -s synth/dining/scene.json -o @OUT@/p.json path orbit --frames 4
              --pivot 1,2)
ibr_cli_error(view.error.path_unknown_view ibr-view 1 [[no display view "nope"]]
              @OUT@/p.json -s synth/dining/scene.json -o @OUT@/p.json path interpolate main,nope
              --frames 4)
ibr_cli_error(export.error.camera_file_missing ibr-export 1
              [[--cameras @OUT@/nope\.json: @OUT@/nope\.json: no such file]] @OUT@/ns
              -s synth/dining/scene.json --format nerfstudio --cameras @OUT@/nope.json -o @OUT@/ns)
ibr_cli_error(export.usage.cameras_mixed ibr-export 2
              [[--cameras: views goes alone, not with camera files]] @OUT@/ns
              -s synth/dining/scene.json --format nerfstudio --cameras views @OUT@/a.json -o @OUT@/ns)
ibr_cli_error(export.usage.ply_for_colmap ibr-export 2 [[--ply is for nerfstudio]]
              @OUT@/c -s synth/dining/scene.json --format colmap --ply -o @OUT@/c)
ibr_cli_error(export.usage.normals_without_ply ibr-export 2
              [[--normals is for ply \(or nerfstudio with --ply\)]] @OUT@/ns
              -s synth/dining/scene.json --format nerfstudio --normals -o @OUT@/ns)
ibr_cli_error(export.error.colmap_output_folder_missing ibr-export 1
              [[@OUT@/missing/c: cannot write: folder does not exist or is not writable]]
              @OUT@/missing/c -s synth/dining/scene.json --format colmap -o @OUT@/missing/c)
ibr_cli_error(export.usage.ply_extension ibr-export 2 [[-o must end in \.ply with --format ply]]
              @OUT@/points.txt -s synth/dining/scene.json --format ply -o @OUT@/points.txt)
ibr_cli_error(export.usage.voxel_for_nerfstudio ibr-export 2 [[--voxel is for ply]]
              @OUT@/ns -s synth/dining/scene.json --format nerfstudio --voxel 1 -o @OUT@/ns)
ibr_cli_error(export.error.unknown_layer ibr-export 1
              [[no layer "nope" \(layers: 0 layer0\)]] @OUT@/points.ply
              -s synth/dining/scene.json --format ply --layers nope -o @OUT@/points.ply)
ibr_cli_error(export.error.output_not_empty ibr-export 1
              [[synth/dining: exists and is not empty \(--force replaces it\)]] -
              -s synth/dining/scene.json --format nerfstudio -o synth/dining)
ibr_cli_error(export.error.output_folder_missing ibr-export 1
              [[@OUT@/missing/ns: cannot write: folder does not exist or is not writable]]
              @OUT@/missing/ns -s synth/dining/scene.json --format nerfstudio -o @OUT@/missing/ns)
ibr_cli_error(export.error.ply_folder_missing ibr-export 1
              [[@OUT@/missing/p\.ply: cannot write: folder does not exist]] @OUT@/missing/p.ply
              -s synth/dining/scene.json --format ply -o @OUT@/missing/p.ply)
ibr_cli_error(export.usage.references_zero ibr-export 2 [[--references 0: expects auto, all, a count]]
              @OUT@/ns -s synth/dining/scene.json --format nerfstudio --references 0 -o @OUT@/ns)
ibr_cli_error(export.error.references_unknown ibr-export 1
              [[--references: no component named "nope" \(components: ref0, ]] @OUT@/ns
              -s synth/dining/scene.json --format nerfstudio --references nope -o @OUT@/ns)
