file(GLOB shader_sources CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
     *.comp *.vert *.frag)
locshade_add_shaders(locshade_shaders ${shader_sources})
