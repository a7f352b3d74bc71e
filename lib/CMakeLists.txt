# Layers (each depends only on those above it):
#   core   — errors, JSON, images, files           (OpenImageIO, nlohmann_json)
#   camera — camera forms, (eyep, P), matrices       (glm)
#   warp   — McMillan-Bishop warping, point z-buffer
#   scene  — manifests, component loading, importers
add_library(ibr_core STATIC core/json_io.cpp core/file_io.cpp core/image.cpp)
target_include_directories(ibr_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ibr_core PUBLIC nlohmann_json::nlohmann_json PkgConfig::OIIO)

add_library(ibr_camera STATIC camera/camera.cpp)
target_link_libraries(ibr_camera PUBLIC ibr_core glm::glm)

add_library(ibr_warp STATIC warp/warp.cpp)
target_link_libraries(ibr_warp PUBLIC ibr_camera Threads::Threads)

add_library(ibr_scene STATIC scene/scene.cpp scene/import_transforms.cpp
                             scene/import_colmap.cpp scene/import_list.cpp
                             scene/describe.cpp)
target_link_libraries(ibr_scene PUBLIC ibr_warp)
