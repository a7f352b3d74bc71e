# Benchmarks (not tests): run by scripts/bench and scripts/accuracy-vs-time, which build them
# (target ibr-benchmarks); figures go to docs/performance.md. Not part of the default build, so the test
# command does not compile them.
add_executable(bench-warp EXCLUDE_FROM_ALL bench_warp.cpp)
target_link_libraries(bench-warp PRIVATE ibr_testdata)
add_executable(bench-render EXCLUDE_FROM_ALL bench_render.cpp)
target_link_libraries(bench-render PRIVATE ibr_edit)
add_executable(bench-accuracy EXCLUDE_FROM_ALL bench_accuracy.cpp)
target_link_libraries(bench-accuracy PRIVATE ibr_evaluate)
add_executable(bench-skins EXCLUDE_FROM_ALL bench_skins.cpp)
target_link_libraries(bench-skins PRIVATE ibr_evaluate)
add_executable(bench-normals EXCLUDE_FROM_ALL bench_normals.cpp)
target_link_libraries(bench-normals PRIVATE ibr_render)
add_executable(bench-pack EXCLUDE_FROM_ALL bench_pack.cpp)
target_link_libraries(bench-pack PRIVATE ibr_scene)
add_executable(bench-png EXCLUDE_FROM_ALL bench_png.cpp)
target_link_libraries(bench-png PRIVATE ibr_core)
add_executable(bench-fill EXCLUDE_FROM_ALL bench_fill.cpp)
target_link_libraries(bench-fill PRIVATE ibr_evaluate)
add_custom_target(ibr-benchmarks DEPENDS bench-warp bench-render bench-accuracy bench-skins
                                         bench-normals bench-pack bench-png bench-fill)
