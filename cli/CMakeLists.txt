file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(cli_sources)
  add_executable(locshade-replay ${cli_sources})
  target_link_libraries(locshade-replay PRIVATE locshade_engine CLI11::CLI11)
endif()

# locshade-paint: the painter's server (cli/paint). Its page (web/paint, and the
# one module of web/common it imports) is compiled in as a fixed table of
# files, so the server never opens a path a request names and needs nothing
# installed beside it.
set(paint_web ${PROJECT_SOURCE_DIR}/web/paint)
set(common_web ${PROJECT_SOURCE_DIR}/web/common)
# file|table path|content type (UTF-8 text), entries joined by commas. The page
# and its style sheet at the top; its modules as they lie under web/ (paint/*.js,
# common/view.js), so their relative imports resolve as they do in the tree.
set(paint_entries "${paint_web}/index.html||text/html,${paint_web}/index.html|index.html|text/html,${paint_web}/paint.css|paint.css|text/css,${common_web}/view.js|common/view.js|text/javascript")
set(paint_files ${paint_web}/index.html ${paint_web}/paint.css ${common_web}/view.js)
foreach(module brush client expressions gizmo orbit paint session stage stroke timeline)
  string(APPEND paint_entries ",${paint_web}/${module}.js|paint/${module}.js|text/javascript")
  list(APPEND paint_files ${paint_web}/${module}.js)
endforeach()
set(paint_static ${CMAKE_CURRENT_BINARY_DIR}/paint_static_files.cpp)
add_custom_command(OUTPUT ${paint_static}
  COMMAND ${CMAKE_COMMAND} -DOUT=${paint_static} "-DENTRIES=${paint_entries}"
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${paint_files} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "Embedding web/paint" VERBATIM)
# The protocol and the request guard, without Beast (unit-tested);
# Beast stays inside server.cpp (one slow translation unit).
add_library(locshade_paint STATIC paint/protocol.cpp paint/fields.cpp paint/frame_encoding.cpp
  paint/guard.cpp ${paint_static})
target_include_directories(locshade_paint PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(locshade_paint PUBLIC locshade_engine)
add_executable(locshade-paint paint/main.cpp paint/server.cpp common.cpp)
target_link_libraries(locshade-paint PRIVATE locshade_paint CLI11::CLI11 Threads::Threads)
