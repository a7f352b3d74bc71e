# Layers (each depends only on those above it):
#   core   — errors, JSON, images, files    (libpng, OpenEXR, nlohmann_json; OpenImageIO in a plugin)
#   raster — 2D pixel rasters in display space: the polygon fill, selections, intelligent
#            scissors, brush strokes, the paint canvas and its ops file (core and glm only)
#   camera — camera forms, (eyep, P), matrices, motions, framing (resize, magnify)  (glm)
#   warp   — McMillan-Bishop warping, point z-buffer
#   gl     — offscreen OpenGL 4.5 core context, framebuffers, programs  (OSMesa or EGL, dlopen)
#   scene  — manifests, component loading, importers
#   state  — the edit state: layers, sublayers, masks, views, clipboard (docs/state.md), its
#            validator, binding to scenes, the ibr-info summary
#   render — the renderer of draw items: points, lines, triangles, skins, pruning, blending,
#            post-processing, its caches
#   pipeline — the scene pipeline over it: draw lists of a state, reference selection,
#            sequences of frames from one load, camera paths
#   edit   — classification, cut / copy / more / paste, layers, import, painting, export
#            (pipeline, raster)
#   synth  — procedural scenes with ground truth (meshes, rasterized by gl)
add_library(ibr_core STATIC core/json_io.cpp core/file_io.cpp core/image.cpp core/png_io.cpp
                           core/exr_io.cpp core/thread_pool.cpp)
target_include_directories(ibr_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
# PNG and EXR are read and written directly (libpng, OpenEXR: PUBLIC, so the tests can write
# fixtures of every kind); OpenImageIO only in the ibr_oiio plugin below, loaded with dlopen
# the first time a file of another format is read (core/image_plugin.hpp).
target_link_libraries(ibr_core PUBLIC nlohmann_json::nlohmann_json PkgConfig::PNG
                                      OpenEXR::OpenEXR ${CMAKE_DL_LIBS})

# The plugin: OpenImageIO behind a small C ABI (core/oiio_plugin_abi.h). ibr_core finds it in
# the build tree by this compiled-in path (or set_oiio_plugin_path's, or <prefix>/lib/ibr/ installed:
# cmake/install.cmake),
# and every target that reads images (all link ibr_core) has it built first.
add_library(ibr_oiio MODULE core/oiio_plugin.cpp)
target_include_directories(ibr_oiio PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ibr_oiio PRIVATE PkgConfig::OIIO)
set_target_properties(ibr_oiio PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
                                          VISIBILITY_INLINES_HIDDEN ON)
target_compile_definitions(ibr_core PRIVATE IBR_OIIO_PLUGIN_BUILD_PATH="$<TARGET_FILE:ibr_oiio>")
add_dependencies(ibr_core ibr_oiio)

add_library(ibr_raster STATIC raster/polygon_fill.cpp raster/selection.cpp raster/scissors.cpp
                             raster/stroke.cpp raster/canvas.cpp raster/paint_ops.cpp)
target_link_libraries(ibr_raster PUBLIC ibr_core glm::glm)

add_library(ibr_camera STATIC camera/camera.cpp camera/camera_path.cpp camera/framing.cpp
                              camera/motion.cpp)
target_link_libraries(ibr_camera PUBLIC ibr_core glm::glm)

add_library(ibr_warp STATIC warp/warp.cpp)
target_link_libraries(ibr_warp PUBLIC ibr_camera Threads::Threads)

add_library(ibr_gl STATIC gl/context.cpp gl/context_osmesa.cpp gl/context_egl.cpp
                          gl/framebuffer.cpp gl/program.cpp)
target_link_libraries(ibr_gl PUBLIC ibr_core PRIVATE ${CMAKE_DL_LIBS})
# A backend whose header was not found compiles to "not built" (CMakeLists.txt's checks; the
# sources check with __has_include too). -DIBR_HAVE_EGL_H=OFF leaves EGL out on purpose.
if(NOT IBR_HAVE_OSMESA_H)
  target_compile_definitions(ibr_gl PRIVATE IBR_GL_NO_OSMESA)
endif()
if(NOT IBR_HAVE_EGL_H)
  target_compile_definitions(ibr_gl PRIVATE IBR_GL_NO_EGL)
endif()
# Sanitized builds link libOSMesa at start-up instead (the dlopen then finds it loaded): once
# dlopened, LLVM's thread-local storage is dynamic, and gcc 12's LeakSanitizer crashes walking
# it at exit ("Tracer caught signal 11"; ibr-synth teapot, 2 views).
if(IBR_SANITIZE AND IBR_HAVE_OSMESA_H)
  pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
  if(OSMESA_FOUND)
    # (Installed, the package names the library itself: PkgConfig::OSMESA is the build's.)
    target_link_libraries(ibr_gl PUBLIC -Wl,--no-as-needed $<BUILD_INTERFACE:PkgConfig::OSMESA>
                                        $<INSTALL_INTERFACE:OSMesa> -Wl,--as-needed)
  endif()
endif()

add_library(ibr_scene STATIC scene/scene.cpp scene/proxy.cpp scene/pack.cpp scene/import_transforms.cpp
                             scene/import_colmap.cpp scene/import_list.cpp
                             scene/describe.cpp scene/fingerprint.cpp scene/check_json.cpp scene/sky.cpp scene/depth_noise_estimate.cpp
                             scene/depth_fusion.cpp)
# Packed scenes are read with OpenEXRCore (scene/pack.cpp).
target_link_libraries(ibr_scene PUBLIC ibr_warp OpenEXR::OpenEXRCore)

add_library(ibr_state STATIC state/mask.cpp state/paint.cpp state/surface.cpp state/state.cpp state/check.cpp
                            state/bind.cpp state/describe.cpp state/workspace.cpp)
target_link_libraries(ibr_state PUBLIC ibr_scene)

add_library(ibr_render STATIC render/render.cpp render/render_gl.cpp render/mesh.cpp render/prune.cpp render/points.cpp
                              render/post.cpp render/normals.cpp render/gl_cache.cpp
                              render/disk_cache.cpp render/content_key.cpp render/render_context.cpp)
target_link_libraries(ibr_render PUBLIC ibr_state ibr_gl)
# The caches' keys (render/content_key.hpp) carry a hash of the code that makes the values
# it keeps, so a folder kept across any change of that code misses instead of serving a stale
# value; a change of these files configures again.
set(ibr_cache_code render/mesh.cpp render/mesh.hpp render/prune.cpp render/prune.hpp render/render.hpp
                   render/disk_cache.cpp render/content_key.cpp warp/warp.hpp warp/warp.cpp)
set(ibr_cache_text "")
foreach(f IN LISTS ibr_cache_code)
  file(SHA256 ${CMAKE_CURRENT_SOURCE_DIR}/${f} h)
  string(APPEND ibr_cache_text "${f}:${h};")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${f})
endforeach()
string(SHA256 ibr_cache_code_hash "${ibr_cache_text}")
string(SUBSTRING ${ibr_cache_code_hash} 0 16 ibr_cache_code_hash)
set_source_files_properties(render/content_key.cpp PROPERTIES COMPILE_DEFINITIONS
                            IBR_CACHE_CODE="${PROJECT_VERSION}+${ibr_cache_code_hash}")

# Edit operations: classification, cut / copy / paste, layers, views, painting, and the
# tools' operations (view_ops, paint_op, relight_op, extent, export: each tool's main parses its
# command line and calls one of these).
add_library(ibr_edit STATIC edit/classify.cpp edit/removal_zbuffer.cpp edit/grow.cpp edit/take.cpp edit/reach.cpp edit/cut.cpp edit/layers.cpp edit/import.cpp
                            edit/paint.cpp edit/view_ops.cpp edit/paint_op.cpp edit/relight_op.cpp
                            edit/extent.cpp edit/fill.cpp edit/rim_depth.cpp edit/inpaint.cpp
                            edit/export.cpp
                            edit/export_frames.cpp edit/export_ply.cpp edit/export_colmap.cpp
                            edit/export_scene.cpp)
# The scene pipeline over the renderer: draw lists (what a state draws, loaded), reference
# selection, sequences of frames from one load, camera paths.
add_library(ibr_pipeline STATIC pipeline/scene_render.cpp pipeline/draw_list.cpp pipeline/select.cpp
                                pipeline/sequence.cpp pipeline/path_render.cpp)
target_link_libraries(ibr_pipeline PUBLIC ibr_render)

target_link_libraries(ibr_edit PUBLIC ibr_pipeline ibr_raster)

# ibr-synth: procedural scenes with ground truth (CPU geometry; the GL renderer draws them).
add_library(ibr_synth STATIC synth/mesh_builder.cpp synth/teapot.cpp synth/teapot_data.cpp
                             synth/scenes.cpp synth/synth.cpp synth/raster.cpp synth/write.cpp
                             synth/depth_noise.cpp)
target_link_libraries(ibr_synth PUBLIC ibr_warp ibr_gl)

