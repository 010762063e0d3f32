#include "render/video.h"

#include "render/palette.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "render/ffmpeg_api.h"

namespace shakebox::render {

namespace {

std::string avError(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  ffmpeg().av_strerror(code, text, sizeof text);
  return text;
}

[[noreturn]] void fail(const std::string& path, const std::string& what, int code = 0) {
  throw std::runtime_error("cannot write movie '" + path + "': " + what +
                           (code != 0 ? ": " + avError(code) : std::string()));
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

}  // namespace

VideoFormat videoFormatOf(const std::string& path) {
  const std::string ext = lower(std::filesystem::path(path).extension().string());
  if (ext == ".mp4") return VideoFormat::Mp4;
  if (ext == ".gif") return VideoFormat::Gif;
  throw std::invalid_argument("movie '" + path + "': the file name must end in .mp4 (H.264) or " +
                              ".gif");
}

struct VideoWriter::Impl {
  std::string path, temp_path;
  VideoFormat format = VideoFormat::Mp4;
  VideoOptions options;
  int width = 0, height = 0;
  AVFormatContext* fmt = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* sws = nullptr;
  std::unique_ptr<MoviePalette> palette;
  std::size_t frames = 0;
  bool header_written = false, finished = false;

  ~Impl() {
    if (sws) ffmpeg().sws_freeContext(sws);
    if (packet) ffmpeg().av_packet_free(&packet);
    if (frame) ffmpeg().av_frame_free(&frame);
    if (codec) ffmpeg().avcodec_free_context(&codec);
    if (fmt) {
      if (fmt->pb) ffmpeg().avio_closep(&fmt->pb);
      ffmpeg().avformat_free_context(fmt);
    }
    if (!finished && !temp_path.empty()) std::remove(temp_path.c_str());
  }

  void open() {
    const char* muxer = format == VideoFormat::Mp4 ? "mp4" : "gif";
    int rc = ffmpeg().avformat_alloc_output_context2(&fmt, nullptr, muxer, temp_path.c_str());
    if (rc < 0 || fmt == nullptr) fail(path, std::string("no ") + muxer + " muxer", rc);
    const AVCodec* encoder = nullptr;
    if (format == VideoFormat::Mp4) {
      encoder = ffmpeg().avcodec_find_encoder_by_name("libx264");
      if (encoder == nullptr) encoder = ffmpeg().avcodec_find_encoder(AV_CODEC_ID_H264);
      if (encoder == nullptr)
        fail(path, "this FFmpeg has no H.264 encoder (Debian's libavcodec59 has libx264)");
    } else {
      encoder = ffmpeg().avcodec_find_encoder(AV_CODEC_ID_GIF);
      if (encoder == nullptr) fail(path, "this FFmpeg has no GIF encoder");
    }
    codec = ffmpeg().avcodec_alloc_context3(encoder);
    codec->width = width;
    codec->height = height;
    const AVRational rate = ffmpeg().av_d2q(options.fps, 100000);
    codec->time_base = av_inv_q(rate);
    codec->framerate = rate;
    codec->pix_fmt = format == VideoFormat::Mp4 ? AV_PIX_FMT_YUV420P : AV_PIX_FMT_PAL8;
    if (format == VideoFormat::Mp4) {
      codec->gop_size = std::max(1, static_cast<int>(std::lround(2 * options.fps)));
      ffmpeg().av_opt_set(codec->priv_data, "preset", "fast", 0);
      ffmpeg().av_opt_set_int(codec->priv_data, "crf", options.crf, 0);
    }
    if (fmt->oformat->flags & AVFMT_GLOBALHEADER) codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    rc = ffmpeg().avcodec_open2(codec, encoder, nullptr);
    if (rc < 0) fail(path, std::string("cannot open the ") + encoder->name + " encoder", rc);
    stream = ffmpeg().avformat_new_stream(fmt, nullptr);
    stream->time_base = codec->time_base;
    stream->avg_frame_rate = rate;
    ffmpeg().avcodec_parameters_from_context(stream->codecpar, codec);
    rc = ffmpeg().avio_open(&fmt->pb, temp_path.c_str(), AVIO_FLAG_WRITE);
    if (rc < 0) fail(path, "cannot open " + temp_path, rc);
    AVDictionary* mux_options = nullptr;
    if (format == VideoFormat::Mp4) ffmpeg().av_dict_set(&mux_options, "movflags", "+faststart", 0);
    rc = ffmpeg().avformat_write_header(fmt, &mux_options);
    ffmpeg().av_dict_free(&mux_options);
    if (rc < 0) fail(path, "cannot write the header", rc);
    header_written = true;
    frame = ffmpeg().av_frame_alloc();
    frame->format = codec->pix_fmt;
    frame->width = width;
    frame->height = height;
    rc = ffmpeg().av_frame_get_buffer(frame, 0);
    if (rc < 0) fail(path, "cannot allocate a frame", rc);
    packet = ffmpeg().av_packet_alloc();
    if (format == VideoFormat::Mp4) {
      sws = ffmpeg().sws_getContext(width, height, AV_PIX_FMT_RGBA, width, height,
                                    AV_PIX_FMT_YUV420P, SWS_BICUBIC, nullptr, nullptr, nullptr);
      if (sws == nullptr) fail(path, "no RGBA -> YUV 4:2:0 conversion");
    }
  }

  void drain(bool flush) {
    int rc = ffmpeg().avcodec_send_frame(codec, flush ? nullptr : frame);
    if (rc < 0) fail(path, "the encoder refused a frame", rc);
    while ((rc = ffmpeg().avcodec_receive_packet(codec, packet)) == 0) {
      ffmpeg().av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      rc = ffmpeg().av_interleaved_write_frame(fmt, packet);
      if (rc < 0) fail(path, "cannot write a packet", rc);
    }
    if (rc != AVERROR(EAGAIN) && rc != AVERROR_EOF) fail(path, "the encoder failed", rc);
  }

  // One palette for the movie, from the first frame (render/palette.h).
  void toPalette(const Image& image) {
    if (!palette) palette = std::make_unique<MoviePalette>(image);
    palette->map(image, options.gif_dithering, frame->data[0], frame->linesize[0]);
    std::copy(palette->argb().begin(), palette->argb().end(),
              reinterpret_cast<std::uint32_t*>(frame->data[1]));
  }
};

VideoWriter::VideoWriter(const std::string& path, int width, int height,
                         const VideoOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.path = path;
  m.format = videoFormatOf(path);
  m.options = options;
  const double max_fps = m.format == VideoFormat::Gif ? 50.0 : 120.0;
  if (!(options.fps >= 1.0 && options.fps <= max_fps)) {
    throw std::invalid_argument("--fps " + std::to_string(options.fps) + " is outside 1.." +
                                std::to_string(static_cast<int>(max_fps)) +
                                (m.format == VideoFormat::Gif ? " (GIF counts in 1/100 s)" : ""));
  }
  if (width < 16 || height < 16 ||
      (m.format == VideoFormat::Mp4 && (width % 2 != 0 || height % 2 != 0))) {
    throw std::invalid_argument("movie size " + std::to_string(width) + "x" +
                                std::to_string(height) +
                                ": each side must be at least 16 pixels, and even for MP4");
  }
  m.width = width;
  m.height = height;
  m.temp_path = path + ".part";
  ffmpeg().av_log_set_level(AV_LOG_ERROR);
  m.open();
}

VideoWriter::~VideoWriter() = default;

void VideoWriter::addFrame(const Image& image) {
  Impl& m = *impl_;
  if (image.width() != m.width || image.height() != m.height)
    throw std::invalid_argument("movie frame of " + std::to_string(image.width()) + "x" +
                                std::to_string(image.height()) + " pixels, the movie is " +
                                std::to_string(m.width) + "x" + std::to_string(m.height));
  const int rc = ffmpeg().av_frame_make_writable(m.frame);
  if (rc < 0) fail(m.path, "frame not writable", rc);
  if (m.format == VideoFormat::Mp4) {
    const std::uint8_t* src[1] = {image.bytes().data()};
    const int stride[1] = {4 * m.width};
    ffmpeg().sws_scale(m.sws, src, stride, 0, m.height, m.frame->data, m.frame->linesize);
  } else {
    m.toPalette(image);
  }
  m.frame->pts = static_cast<std::int64_t>(m.frames);
  m.drain(false);
  ++m.frames;
}

void VideoWriter::finish() {
  Impl& m = *impl_;
  if (m.finished) return;
  m.drain(true);
  const int rc = ffmpeg().av_write_trailer(m.fmt);
  if (rc < 0) fail(m.path, "cannot write the trailer", rc);
  ffmpeg().avio_closep(&m.fmt->pb);
  std::error_code ec;
  std::filesystem::rename(m.temp_path, m.path, ec);
  if (ec) fail(m.path, "cannot rename " + m.temp_path + " into place: " + ec.message());
  m.finished = true;
}

std::size_t VideoWriter::frames() const {
  return impl_->frames;
}

const char* VideoWriter::codecName() const {
  return impl_->codec->codec->name;
}

DecodedVideo decodeVideo(const std::string& path) {
  auto bad = [&](const std::string& what, int code = 0) {
    return std::runtime_error("cannot decode movie '" + path + "': " + what +
                              (code != 0 ? ": " + avError(code) : std::string()));
  };
  AVFormatContext* fmt = nullptr;
  int rc = ffmpeg().avformat_open_input(&fmt, path.c_str(), nullptr, nullptr);
  if (rc < 0) throw bad("cannot open", rc);
  struct Cleanup {
    AVFormatContext** fmt;
    AVCodecContext* codec = nullptr;
    AVFrame* frame = nullptr;
    AVPacket* packet = nullptr;
    SwsContext* sws = nullptr;
    ~Cleanup() {
      if (sws) ffmpeg().sws_freeContext(sws);
      if (packet) ffmpeg().av_packet_free(&packet);
      if (frame) ffmpeg().av_frame_free(&frame);
      if (codec) ffmpeg().avcodec_free_context(&codec);
      ffmpeg().avformat_close_input(fmt);
    }
  } c{&fmt};
  rc = ffmpeg().avformat_find_stream_info(fmt, nullptr);
  if (rc < 0) throw bad("no stream information", rc);
  const AVCodec* decoder = nullptr;
  const int index = ffmpeg().av_find_best_stream(fmt, AVMEDIA_TYPE_VIDEO, -1, -1, &decoder, 0);
  if (index < 0 || decoder == nullptr) throw bad("no video stream", index);
  AVStream* stream = fmt->streams[index];
  c.codec = ffmpeg().avcodec_alloc_context3(decoder);
  ffmpeg().avcodec_parameters_to_context(c.codec, stream->codecpar);
  rc = ffmpeg().avcodec_open2(c.codec, decoder, nullptr);
  if (rc < 0) throw bad("cannot open the decoder", rc);
  DecodedVideo out;
  out.codec = decoder->name;
  const AVRational rate =
      stream->avg_frame_rate.num != 0 ? stream->avg_frame_rate : stream->r_frame_rate;
  out.fps = rate.den != 0 ? av_q2d(rate) : 0.0;
  c.frame = ffmpeg().av_frame_alloc();
  c.packet = ffmpeg().av_packet_alloc();
  auto receive = [&]() {
    while (ffmpeg().avcodec_receive_frame(c.codec, c.frame) == 0) {
      Image image(c.frame->width, c.frame->height);
      c.sws = ffmpeg().sws_getCachedContext(
          c.sws, c.frame->width, c.frame->height, static_cast<AVPixelFormat>(c.frame->format),
          c.frame->width, c.frame->height, AV_PIX_FMT_RGBA, SWS_BICUBIC | SWS_ACCURATE_RND, nullptr,
          nullptr, nullptr);
      std::uint8_t* dst[1] = {image.bytes().data()};
      const int stride[1] = {4 * image.width()};
      ffmpeg().sws_scale(c.sws, c.frame->data, c.frame->linesize, 0, c.frame->height, dst, stride);
      for (std::size_t i = 3; i < image.bytes().size(); i += 4) image.bytes()[i] = 255;
      out.frames.push_back(std::move(image));
    }
  };
  while (ffmpeg().av_read_frame(fmt, c.packet) >= 0) {
    if (c.packet->stream_index == index) {
      rc = ffmpeg().avcodec_send_packet(c.codec, c.packet);
      if (rc < 0 && rc != AVERROR(EAGAIN)) {
        ffmpeg().av_packet_unref(c.packet);
        throw bad("corrupt packet", rc);
      }
      receive();
    }
    ffmpeg().av_packet_unref(c.packet);
  }
  ffmpeg().avcodec_send_packet(c.codec, nullptr);
  receive();
  return out;
}

}  // namespace shakebox::render
