// Video files from rendered frames: H.264 (libx264, GPL) or MPEG-4 part 2 (libavcodec's own
// encoder, LGPL) in MP4, through libavcodec / libavformat / libswscale (ffmpeg 5.1).
//
// yuv420p (players expect it; it needs even width and height), the codec's global header and
// `movflags=+faststart` (the index first, so the file plays while it downloads). Frames are
// converted and encoded on a thread of the writer's own, so the caller renders frame n + 1
// while frame n is encoded; at most `queue` frames wait. The file is written under a temporary
// name and renamed into place by finish(): a failure, or a writer destroyed without finish(),
// leaves no half-written file.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "render/image.hpp"

namespace asymov::ui {

struct VideoOptions {
  int width = 1280, height = 720;  ///< even
  int fps = 30;
  /// "libx264" (H.264, the default) or "mpeg4" (no GPL code involved), or any libavcodec video
  /// encoder name that takes yuv420p.
  std::string encoder = "libx264";
  std::string preset = "veryfast";  ///< x264 preset
  int crf = 20;                     ///< x264 quality (lower: better, larger)
  int queue = 3;                    ///< frames waiting for the encoder thread
};

/// The encoders of the list that this libavcodec has, for --help and messages.
std::vector<std::string> available_encoders();

class VideoWriter {
 public:
  VideoWriter();
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  /// Opens `path` (written as path.tmp.PID until finish()). False and `error` on failure.
  bool open(const std::string& path, const VideoOptions& opts, std::string& error);
  /// Queues one frame (opts' size, RGBA, top row first); blocks while the queue is full. False
  /// once encoding failed (error() says why).
  bool push(Image frame);
  /// Flushes the encoder, writes the index, renames the file into place.
  bool finish(std::string& error);
  std::string error() const;
  /// Frames encoded so far.
  int frames() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace asymov::ui
