file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(cli_sources)
  add_executable(locshade-replay ${cli_sources})
  target_link_libraries(locshade-replay PRIVATE locshade_engine CLI11::CLI11)
endif()

# locshade-paint: the painter's server (cli/paint). Its page (web/paint) is
# compiled in as a fixed table of files, so the server never opens a path a
# request names and needs nothing installed beside it.
set(paint_web ${PROJECT_SOURCE_DIR}/web/paint)
# file|table path|content type (UTF-8 text), entries joined by commas.
set(paint_entries "${paint_web}/index.html||text/html,${paint_web}/index.html|index.html|text/html,${paint_web}/paint.js|paint.js|text/javascript,${paint_web}/paint.css|paint.css|text/css")
set(paint_static ${CMAKE_CURRENT_BINARY_DIR}/paint_static_files.cpp)
add_custom_command(OUTPUT ${paint_static}
  COMMAND ${CMAKE_COMMAND} -DOUT=${paint_static} "-DENTRIES=${paint_entries}"
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${paint_web}/index.html ${paint_web}/paint.js ${paint_web}/paint.css
          ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "Embedding web/paint" VERBATIM)
# The protocol and the request guard, without Beast (unit-tested);
# Beast stays inside server.cpp (one slow translation unit).
add_library(locshade_paint STATIC paint/protocol.cpp paint/fields.cpp paint/guard.cpp ${paint_static})
target_include_directories(locshade_paint PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(locshade_paint PUBLIC locshade_engine)
add_executable(locshade-paint paint/main.cpp paint/server.cpp common.cpp)
target_link_libraries(locshade-paint PRIVATE locshade_paint CLI11::CLI11 Threads::Threads)
