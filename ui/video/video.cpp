#include "video/video.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <unistd.h>

#include <condition_variable>
#include <cstdio>
#include <deque>
#include <mutex>
#include <thread>

namespace asymov::ui {

namespace {

std::string av_error(int code) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, buf, sizeof buf);
  return buf;
}

}  // namespace

std::vector<std::string> available_encoders() {
  std::vector<std::string> out;
  for (const char* name : {"libx264", "libopenh264", "mpeg4"})
    if (avcodec_find_encoder_by_name(name)) out.emplace_back(name);
  return out;
}

struct VideoWriter::Impl {
  VideoOptions opts;
  std::string path, tmp;
  AVFormatContext* fmt = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  SwsContext* sws = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  std::int64_t next_pts = 0;
  bool header_written = false;
  bool finished = false;

  std::thread worker;
  mutable std::mutex mutex;
  std::condition_variable cv;
  std::deque<Image> queue;
  bool closing = false;
  std::string failure;  // guarded by mutex
  int encoded = 0;      // guarded by mutex

  ~Impl() {
    stop_worker();
    cleanup();
    if (!finished && !tmp.empty()) std::remove(tmp.c_str());
  }

  void cleanup() {
    if (fmt && fmt->pb) avio_closep(&fmt->pb);
    if (fmt) avformat_free_context(fmt);
    fmt = nullptr;
    if (codec) avcodec_free_context(&codec);
    if (frame) av_frame_free(&frame);
    if (packet) av_packet_free(&packet);
    if (sws) sws_freeContext(sws);
    sws = nullptr;
  }

  void stop_worker() {
    {
      std::lock_guard<std::mutex> lock(mutex);
      closing = true;
    }
    cv.notify_all();
    if (worker.joinable()) worker.join();
  }

  void fail(const std::string& why) {
    std::lock_guard<std::mutex> lock(mutex);
    if (failure.empty()) failure = why;
  }

  bool failed() const {
    std::lock_guard<std::mutex> lock(mutex);
    return !failure.empty();
  }

  /// Sends a frame (nullptr: drain) and writes every packet the encoder gives back.
  bool encode(AVFrame* f) {
    int rc = avcodec_send_frame(codec, f);
    if (rc < 0) {
      fail("encoding a frame failed: " + av_error(rc));
      return false;
    }
    for (;;) {
      rc = avcodec_receive_packet(codec, packet);
      if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF) return true;
      if (rc < 0) {
        fail("encoding failed: " + av_error(rc));
        return false;
      }
      av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      rc = av_interleaved_write_frame(fmt, packet);
      av_packet_unref(packet);
      if (rc < 0) {
        fail(path + ": cannot write (" + av_error(rc) + ")");
        return false;
      }
    }
  }

  bool convert_and_encode(const Image& img) {
    int rc = av_frame_make_writable(frame);
    if (rc < 0) {
      fail("frame buffer: " + av_error(rc));
      return false;
    }
    const std::uint8_t* src[1] = {img.rgba.data()};
    const int stride[1] = {img.width * 4};
    sws_scale(sws, src, stride, 0, img.height, frame->data, frame->linesize);
    frame->pts = next_pts++;
    return encode(frame);
  }

  void run() {
    for (;;) {
      Image img;
      {
        std::unique_lock<std::mutex> lock(mutex);
        cv.wait(lock, [&] { return closing || !queue.empty(); });
        if (queue.empty()) return;  // closing, everything encoded
        img = std::move(queue.front());
        queue.pop_front();
      }
      cv.notify_all();
      if (!failed() && convert_and_encode(img)) {
        std::lock_guard<std::mutex> lock(mutex);
        ++encoded;
      }
    }
  }
};

VideoWriter::VideoWriter() : impl_(std::make_unique<Impl>()) {}
VideoWriter::~VideoWriter() = default;

bool VideoWriter::open(const std::string& path, const VideoOptions& o, std::string& error) {
  Impl& d = *impl_;
  // libav's log level is process-global; this is the one place that sets it: errors only (x264
  // prints its statistics otherwise), and they reach us as return codes anyway.
  av_log_set_level(AV_LOG_ERROR);
  d.opts = o;
  d.path = path;
  if (o.width <= 0 || o.height <= 0 || o.width % 2 || o.height % 2) {
    error = "video size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
            " must be positive and even (yuv420p)";
    return false;
  }
  if (o.fps <= 0 || o.fps > 240) {
    error = "--fps " + std::to_string(o.fps) + " is out of range (1 to 240)";
    return false;
  }
  const AVCodec* c = avcodec_find_encoder_by_name(o.encoder.c_str());
  if (!c || c->type != AVMEDIA_TYPE_VIDEO) {
    std::string have;
    for (const auto& e : available_encoders()) have += (have.empty() ? "" : ", ") + e;
    error =
        "video encoder '" + o.encoder + "' is not available (this libavcodec has: " + have + ")";
    return false;
  }
  d.tmp = path + ".tmp." + std::to_string(::getpid());
  int rc = avformat_alloc_output_context2(&d.fmt, nullptr, "mp4", d.tmp.c_str());
  if (rc < 0 || !d.fmt) {
    error = "cannot set up an MP4 file: " + av_error(rc);
    return false;
  }
  d.stream = avformat_new_stream(d.fmt, nullptr);
  d.codec = avcodec_alloc_context3(c);
  if (!d.stream || !d.codec) {
    error = "out of memory setting up the encoder";
    return false;
  }
  d.codec->width = o.width;
  d.codec->height = o.height;
  d.codec->time_base = AVRational{1, o.fps};
  d.codec->framerate = AVRational{o.fps, 1};
  d.codec->pix_fmt = AV_PIX_FMT_YUV420P;
  d.codec->gop_size = 2 * o.fps;  // a key frame every 2 s: seekable in players
  d.codec->color_range = AVCOL_RANGE_MPEG;
  d.codec->colorspace = AVCOL_SPC_SMPTE170M;   // swscale's default RGB -> YUV matrix (BT.601)
  d.codec->color_primaries = AVCOL_PRI_BT709;  // sRGB primaries
  d.codec->color_trc = AVCOL_TRC_IEC61966_2_1;
  if (d.fmt->oformat->flags & AVFMT_GLOBALHEADER) d.codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  AVDictionary* copts = nullptr;
  if (o.encoder == "libx264") {
    av_dict_set(&copts, "preset", o.preset.c_str(), 0);
    av_dict_set(&copts, "crf", std::to_string(o.crf).c_str(), 0);
  } else if (o.encoder == "mpeg4") {
    d.codec->bit_rate =
        static_cast<std::int64_t>(o.width) * o.height * o.fps / 6;  // ~4.6 Mb/s at 720p30
    d.codec->max_b_frames = 2;
  }
  rc = avcodec_open2(d.codec, c, &copts);
  av_dict_free(&copts);
  if (rc < 0) {
    error = "cannot open the " + o.encoder + " encoder: " + av_error(rc);
    return false;
  }
  rc = avcodec_parameters_from_context(d.stream->codecpar, d.codec);
  d.stream->time_base = d.codec->time_base;
  d.stream->avg_frame_rate = d.codec->framerate;
  if (rc >= 0) rc = avio_open(&d.fmt->pb, d.tmp.c_str(), AVIO_FLAG_WRITE);
  if (rc < 0) {
    error = path + ": cannot write (" + av_error(rc) + ")";
    return false;
  }
  AVDictionary* mopts = nullptr;
  av_dict_set(&mopts, "movflags", "+faststart", 0);
  rc = avformat_write_header(d.fmt, &mopts);
  av_dict_free(&mopts);
  if (rc < 0) {
    error = path + ": cannot write the MP4 header (" + av_error(rc) + ")";
    return false;
  }
  d.header_written = true;
  d.frame = av_frame_alloc();
  d.packet = av_packet_alloc();
  if (!d.frame || !d.packet) {
    error = "out of memory setting up the encoder";
    return false;
  }
  d.frame->format = AV_PIX_FMT_YUV420P;
  d.frame->width = o.width;
  d.frame->height = o.height;
  rc = av_frame_get_buffer(d.frame, 0);
  if (rc < 0) {
    error = "frame buffer: " + av_error(rc);
    return false;
  }
  d.sws = sws_getContext(o.width, o.height, AV_PIX_FMT_RGBA, o.width, o.height, AV_PIX_FMT_YUV420P,
                         SWS_POINT, nullptr, nullptr, nullptr);
  if (!d.sws) {
    error = "cannot set up the RGBA -> yuv420p conversion";
    return false;
  }
  d.worker = std::thread([&d] { d.run(); });
  return true;
}

bool VideoWriter::push(Image img) {
  Impl& d = *impl_;
  if (img.width != d.opts.width || img.height != d.opts.height) {
    d.fail("frame of " + std::to_string(img.width) + "x" + std::to_string(img.height) +
           " pushed to a " + std::to_string(d.opts.width) + "x" + std::to_string(d.opts.height) +
           " video");
    return false;
  }
  std::unique_lock<std::mutex> lock(d.mutex);
  d.cv.wait(lock, [&] {
    return static_cast<int>(d.queue.size()) < std::max(1, d.opts.queue) || !d.failure.empty();
  });
  if (!d.failure.empty()) return false;
  d.queue.push_back(std::move(img));
  lock.unlock();
  d.cv.notify_all();
  return true;
}

bool VideoWriter::finish(std::string& error) {
  Impl& d = *impl_;
  d.stop_worker();
  if (d.failed()) {
    error = this->error();
    return false;
  }
  if (!d.encode(nullptr)) {
    error = this->error();
    return false;
  }
  int rc = av_write_trailer(d.fmt);
  if (rc < 0) {
    error = d.path + ": cannot finish the MP4 file (" + av_error(rc) + ")";
    return false;
  }
  rc = avio_closep(&d.fmt->pb);
  if (rc < 0) {
    error = d.path + ": cannot write (" + av_error(rc) + ")";
    return false;
  }
  if (std::rename(d.tmp.c_str(), d.path.c_str()) != 0) {
    error = d.path + ": cannot rename the finished file into place";
    return false;
  }
  d.finished = true;
  return true;
}

std::string VideoWriter::error() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->failure;
}

int VideoWriter::frames() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->encoded;
}

}  // namespace asymov::ui
