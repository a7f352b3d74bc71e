# One executable per tool; each main parses, validates and calls one library function.
add_library(ibr_tool INTERFACE)
target_include_directories(ibr_tool INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ibr_tool INTERFACE CLI11::CLI11)
# A main parses options and calls the library: its code is CLI11's, whose optimization at -O3
# buys nothing a user can time and costs a third of each main's compile (the work is in lib/,
# at -O3).
target_compile_options(ibr_tool INTERFACE $<$<CONFIG:Release>:-O1>)

add_executable(ibr-scene ibr-scene.cpp)
target_link_libraries(ibr-scene PRIVATE ibr_scene ibr_tool)
add_executable(ibr-info ibr-info.cpp)
target_link_libraries(ibr-info PRIVATE ibr_edit ibr_tool)

add_executable(ibr-render ibr-render.cpp)
target_link_libraries(ibr-render PRIVATE ibr_edit ibr_tool)

add_executable(ibr-synth ibr-synth.cpp)
target_link_libraries(ibr-synth PRIVATE ibr_synth ibr_tool)

# The editing tools.
foreach(t ibr-cut ibr-paste ibr-layer ibr-skin ibr-view ibr-import ibr-paint ibr-relight
          ibr-fill ibr-export)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE ibr_edit ibr_tool)
endforeach()
