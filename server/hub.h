#pragma once
// The telemetry hub: simulation threads append frames to a run's channel, WebSocket sessions
// read them. A channel keeps every frame of its run (shared, immutable, serialized once), so a
// session that joins late reads the run from its first sample and then follows the live ones
// with no gap and no duplicate; each session keeps its own read position, so a slow client
// never holds back the simulation or another client. Simulation threads never touch sockets:
// they only append and wake listeners, which post to their own strands.

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace lass::server {

struct Frame {
  enum class Kind { kSample, kEvent, kEnd } kind = Kind::kSample;
  std::int64_t seq = 0;                        // samples: 0, 1, 2, ...
  std::shared_ptr<const nlohmann::json> data;  // sample or event object (null for end)
  std::string text;                            // the whole frame as sent
};
using FramePtr = std::shared_ptr<const Frame>;

FramePtr make_sample_frame(std::int64_t seq, nlohmann::json data);
FramePtr make_event_frame(nlohmann::json data);
FramePtr make_end_frame(const std::string& status);

class Listener {
 public:
  virtual ~Listener() = default;
  virtual void wake() = 0;  // new frames; must not block (post to a strand)
};

class Channel {
 public:
  void append(FramePtr f);
  void close(const std::string& status);  // appends the end frame
  // Frames from index `from`, at most `max`.
  std::vector<FramePtr> read(std::size_t from, std::size_t max) const;
  std::size_t size() const;
  bool closed() const;
  void listen(const std::shared_ptr<Listener>& l);

 private:
  void wake_all();
  mutable std::mutex mutex_;
  std::vector<FramePtr> frames_;
  std::vector<std::weak_ptr<Listener>> listeners_;
  bool closed_ = false;
};

class Hub {
 public:
  std::shared_ptr<Channel> create(std::int64_t run_id);
  std::shared_ptr<Channel> find(std::int64_t run_id) const;
  void erase(std::int64_t run_id);  // once the run's final state is committed to the store

 private:
  mutable std::mutex mutex_;
  std::map<std::int64_t, std::shared_ptr<Channel>> channels_;
};

}  // namespace lass::server
