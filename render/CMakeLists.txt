# Headless figures: OSMesa (through the GlContext interface) for the pixels,
# FreeType for the type, libpng for the files, FFmpeg's libraries and
# libimagequant for movies. Takes plain data, never engine types.
add_library(shakebox_render
  canvas.cpp
  color.cpp
  colormap.cpp
  field.cpp
  scalar_field.cpp
  force_network.cpp
  heatmap.cpp
  figure.cpp
  geometry.cpp
  gl_api.cpp
  gl_context.cpp
  image.cpp
  image_compare.cpp
  osmesa_context.cpp
  png_io.cpp
  plot.cpp
  renderer.cpp
  results_plot.cpp
  schematic.cpp
  snapshot.cpp
  ticks.cpp
  text.cpp
  movie.cpp
  palette.cpp
  video.cpp
  ffmpeg_api.cpp
  shared_library.cpp
)
add_library(shakebox::render ALIAS shakebox_render)
target_include_directories(shakebox_render PUBLIC ${PROJECT_SOURCE_DIR})
# results_plot.h adapts analysis results (analysis -> render, never back).
target_link_libraries(shakebox_render PUBLIC shakebox::analysis)
target_link_libraries(shakebox_render PRIVATE PNG::PNG Freetype::Freetype PkgConfig::IMAGEQUANT
                      shakebox::version ${CMAKE_DL_LIBS})
# OSMesa and FFmpeg are opened when first drawn with or encoded to
# (render/shared_library.h): their headers only, no link.
target_include_directories(shakebox_render SYSTEM PRIVATE
                           $<TARGET_PROPERTY:PkgConfig::OSMESA,INTERFACE_INCLUDE_DIRECTORIES>
                           $<TARGET_PROPERTY:PkgConfig::FFMPEG,INTERFACE_INCLUDE_DIRECTORIES>)
shakebox_warnings(shakebox_render)
