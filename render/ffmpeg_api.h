#pragma once
// The FFmpeg functions render/video.cpp calls, as pointers filled from
// libavutil, libavcodec, libavformat and libswscale when the first movie is
// written or read (render/shared_library.h says why not at program start).
// The headers still give every type and signature; the sonames follow the
// major versions those headers declare.
extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

namespace shakebox::render {

#define SHAKEBOX_FFMPEG_FUNCTIONS(X)          \
  X(avutil, av_strerror)                      \
  X(avutil, av_d2q)                           \
  X(avutil, av_opt_set)                       \
  X(avutil, av_opt_set_int)                   \
  X(avutil, av_dict_set)                      \
  X(avutil, av_dict_free)                     \
  X(avutil, av_frame_alloc)                   \
  X(avutil, av_frame_free)                    \
  X(avutil, av_frame_get_buffer)              \
  X(avutil, av_frame_make_writable)           \
  X(avutil, av_log_set_level)                 \
  X(avcodec, avcodec_find_encoder_by_name)    \
  X(avcodec, avcodec_find_encoder)            \
  X(avcodec, avcodec_alloc_context3)          \
  X(avcodec, avcodec_free_context)            \
  X(avcodec, avcodec_open2)                   \
  X(avcodec, avcodec_parameters_from_context) \
  X(avcodec, avcodec_parameters_to_context)   \
  X(avcodec, avcodec_send_frame)              \
  X(avcodec, avcodec_receive_packet)          \
  X(avcodec, avcodec_send_packet)             \
  X(avcodec, avcodec_receive_frame)           \
  X(avcodec, av_packet_alloc)                 \
  X(avcodec, av_packet_free)                  \
  X(avcodec, av_packet_unref)                 \
  X(avcodec, av_packet_rescale_ts)            \
  X(avformat, avformat_alloc_output_context2) \
  X(avformat, avformat_free_context)          \
  X(avformat, avformat_new_stream)            \
  X(avformat, avformat_write_header)          \
  X(avformat, av_interleaved_write_frame)     \
  X(avformat, av_write_trailer)               \
  X(avformat, avio_open)                      \
  X(avformat, avio_closep)                    \
  X(avformat, avformat_open_input)            \
  X(avformat, avformat_close_input)           \
  X(avformat, avformat_find_stream_info)      \
  X(avformat, av_find_best_stream)            \
  X(avformat, av_read_frame)                  \
  X(swscale, sws_getContext)                  \
  X(swscale, sws_getCachedContext)            \
  X(swscale, sws_freeContext)                 \
  X(swscale, sws_scale)

struct FfmpegApi {
#define SHAKEBOX_FFMPEG_POINTER(library, name) decltype(&::name) name = nullptr;
  SHAKEBOX_FFMPEG_FUNCTIONS(SHAKEBOX_FFMPEG_POINTER)
#undef SHAKEBOX_FFMPEG_POINTER
};

// Opens the four libraries on the first call; throws std::runtime_error
// naming the library (and its Debian package) that is missing.
const FfmpegApi& ffmpeg();

}  // namespace shakebox::render
