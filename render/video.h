#pragma once
// Movies from rendered frames: MP4 (H.264, yuv420p, through FFmpeg's
// libavcodec/libavformat/libswscale) and GIF (one palette for the whole movie,
// chosen by libimagequant from the first frame, render/palette.h; encoded by
// libavcodec).
// The libraries, not the ffmpeg program: no binary to find on PATH, errors
// with their reasons in-process, and the tests decode the files back with
// the same code.
#include <memory>
#include <string>
#include <vector>

#include "render/image.h"

namespace shakebox::render {

enum class VideoFormat { Mp4, Gif };

// From the file name: ".mp4" or ".gif" (any case); throws
// std::invalid_argument naming the path and the allowed endings otherwise.
VideoFormat videoFormatOf(const std::string& path);

struct VideoOptions {
  double fps = 24.0;
  // MP4: x264's constant rate factor (0 lossless .. 51; 18 is visually clean).
  int crf = 18;
  // GIF: Floyd–Steinberg dithering onto the movie's palette, 0 (none) .. 1.
  float gif_dithering = 1.0f;
};

// Writes frames of one size into a temporary file beside `path`, renamed into
// place by finish(): a failure or a kill never leaves a half movie at `path`.
// Throws std::runtime_error naming the path and the library's reason.
class VideoWriter {
 public:
  // width and height must be even for MP4 (yuv420p); throws
  // std::invalid_argument otherwise, or for fps outside 1..120 (GIF: 1..50).
  VideoWriter(const std::string& path, int width, int height, const VideoOptions& options = {});
  ~VideoWriter();  // without finish(): removes the temporary file
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  void addFrame(const Image& frame);  // RGBA, the writer's size
  void finish();
  std::size_t frames() const;
  const char* codecName() const;  // "libx264", "gif"

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct DecodedVideo {
  std::vector<Image> frames;  // RGBA, opaque
  double fps = 0.0;
  std::string codec;
};
// Decodes every frame (tests, and whoever wants to look at a movie's pixels).
// Throws std::runtime_error naming the path.
DecodedVideo decodeVideo(const std::string& path);

}  // namespace shakebox::render
