#pragma once
// The telemetry hub: simulation threads append frames to a run's channel, WebSocket sessions
// read them. A live run's channel keeps its last `keep` frames (shared, immutable, serialized
// once), so its memory is bounded whatever the run's length: a session that joins late reads
// from the oldest frame kept (the run's first sample while the run is shorter than that; the
// older samples are in the archive, GET /api/runs/{id}/samples) and then follows the live ones
// with no gap and no duplicate. Frames keep their index in the run, so each session keeps its
// own read position, and a slow client never holds back the simulation or another client.
// Simulation threads never touch sockets: they only append and wake listeners, which post to their
// own strands.

#include <cstdint>
#include <deque>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace lass::server {

struct Frame {
  enum class Kind { kSample, kEvent, kAbortModes, kEnd } kind = Kind::kSample;
  std::int64_t seq = 0;                        // samples: 0, 1, 2, ...
  std::shared_ptr<const nlohmann::json> data;  // sample, event or abort_modes object (null for end)
  std::string text;                            // the whole frame as sent
};
using FramePtr = std::shared_ptr<const Frame>;

FramePtr make_sample_frame(std::int64_t seq, nlohmann::json data);
FramePtr make_event_frame(nlohmann::json data);
// A live abort-modes frame (server/abort_region.h): the object is the frame, {type: abort_modes,
// ...}.
FramePtr make_abort_modes_frame(nlohmann::json frame);
FramePtr make_end_frame(const std::string& status);

class Listener {
 public:
  virtual ~Listener() = default;
  virtual void wake() = 0;  // new frames; must not block (post to a strand)
};

class Channel {
 public:
  // Keeps the last `keep` frames (the end frame is always kept); unbounded by default (a stored
  // run read back whole).
  explicit Channel(std::size_t keep = std::numeric_limits<std::size_t>::max()) : keep_(keep) {}
  void append(FramePtr f);
  void close(const std::string& status);  // appends the end frame
  // Frames from index `pos` (or from the oldest kept, when `pos` fell out of the window), at
  // most `max`; `pos` is moved past them.
  std::vector<FramePtr> read(std::size_t& pos, std::size_t max) const;
  std::size_t size() const;  // frames appended so far (kept or not)
  bool closed() const;
  void listen(const std::shared_ptr<Listener>& l);

 private:
  void wake_all();
  std::size_t keep_;
  mutable std::mutex mutex_;
  std::deque<FramePtr> frames_;  // indexes first_ ...
  std::size_t first_ = 0;
  std::vector<std::weak_ptr<Listener>> listeners_;
  bool closed_ = false;
};

class Hub {
 public:
  // Each live run's channel keeps its last `keep_frames` frames.
  explicit Hub(std::size_t keep_frames = kDefaultKeepFrames) : keep_frames_(keep_frames) {}
  static constexpr std::size_t kDefaultKeepFrames = 4096;
  std::shared_ptr<Channel> create(std::int64_t run_id);
  std::shared_ptr<Channel> find(std::int64_t run_id) const;
  void erase(std::int64_t run_id);  // once the run's final state is committed to the store

 private:
  std::size_t keep_frames_;
  mutable std::mutex mutex_;
  std::map<std::int64_t, std::shared_ptr<Channel>> channels_;
};

}  // namespace lass::server
