#include "render/ffmpeg_api.h"

#include "render/shared_library.h"

namespace shakebox::render {

namespace {

std::string soname(const char* library, int major) {
  return std::string("lib") + library + ".so." + std::to_string(major);
}

FfmpegApi load() {
  const SharedLibrary avutil(soname("avutil", LIBAVUTIL_VERSION_MAJOR), "libavutil57");
  const SharedLibrary avcodec(soname("avcodec", LIBAVCODEC_VERSION_MAJOR), "libavcodec59");
  const SharedLibrary avformat(soname("avformat", LIBAVFORMAT_VERSION_MAJOR), "libavformat59");
  const SharedLibrary swscale(soname("swscale", LIBSWSCALE_VERSION_MAJOR), "libswscale6");
  FfmpegApi api;
#define SHAKEBOX_FFMPEG_BIND(library, name) library.bind(api.name, #name);
  SHAKEBOX_FFMPEG_FUNCTIONS(SHAKEBOX_FFMPEG_BIND)
#undef SHAKEBOX_FFMPEG_BIND
  return api;
}

}  // namespace

const FfmpegApi& ffmpeg() {
  static const FfmpegApi api = load();
  return api;
}

}  // namespace shakebox::render
