# Benchmarks (not tests): run by scripts/bench; figures go to README.
add_executable(bench-warp bench_warp.cpp)
target_link_libraries(bench-warp PRIVATE ibr_testdata)
add_executable(bench-render bench_render.cpp)
target_link_libraries(bench-render PRIVATE ibr_edit)
add_executable(bench-accuracy bench_accuracy.cpp)
target_link_libraries(bench-accuracy PRIVATE ibr_evaluate)
add_executable(bench-skins bench_skins.cpp)
target_link_libraries(bench-skins PRIVATE ibr_evaluate)
