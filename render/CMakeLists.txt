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
)
add_library(shakebox::render ALIAS shakebox_render)
target_include_directories(shakebox_render PUBLIC ${PROJECT_SOURCE_DIR})
# results_plot.h adapts analysis results (analysis -> render, never back).
target_link_libraries(shakebox_render PUBLIC shakebox::analysis)
target_link_libraries(shakebox_render PRIVATE PkgConfig::OSMESA PNG::PNG Freetype::Freetype
                      PkgConfig::FFMPEG PkgConfig::IMAGEQUANT
                      shakebox::version)
shakebox_warnings(shakebox_render)
