#include "server/hub.h"

#include <algorithm>

namespace lass::server {

using nlohmann::json;

// The text json{{"type","sample"},{"seq",seq},{"data",data}}.dump() gives (an object's keys are
// written sorted), built around the sample's own text instead of copying and dumping it again.
FramePtr make_sample_frame(std::int64_t seq, json data) {
  const std::string data_text = data.dump();
  auto f = std::make_shared<Frame>();
  f->kind = Frame::Kind::kSample;
  f->seq = seq;
  const std::string seq_text = std::to_string(seq);
  f->text.reserve(data_text.size() + seq_text.size() + 32);
  f->text.append(R"({"data":)").append(data_text).append(R"(,"seq":)").append(seq_text);
  f->text.append(R"(,"type":"sample"})");
  f->data = std::make_shared<const json>(std::move(data));
  return f;
}

FramePtr make_event_frame(json data) {
  auto f = std::make_shared<Frame>();
  f->kind = Frame::Kind::kEvent;
  f->text = json{{"type", "event"}, {"data", data}}.dump();
  f->data = std::make_shared<const json>(std::move(data));
  return f;
}

FramePtr make_abort_modes_frame(json frame) {
  auto f = std::make_shared<Frame>();
  f->kind = Frame::Kind::kAbortModes;
  f->text = frame.dump();
  f->data = std::make_shared<const json>(std::move(frame));
  return f;
}

FramePtr make_end_frame(const std::string& status) {
  auto f = std::make_shared<Frame>();
  f->kind = Frame::Kind::kEnd;
  f->text = json{{"type", "end"}, {"status", status}}.dump();
  return f;
}

void Channel::append(FramePtr f) {
  {
    std::lock_guard lock(mutex_);
    if (closed_) return;
    frames_.push_back(std::move(f));
    if (frames_.size() > keep_) {
      frames_.pop_front();
      ++first_;
    }
  }
  wake_all();
}

void Channel::close(const std::string& status) {
  {
    std::lock_guard lock(mutex_);
    if (closed_) return;
    frames_.push_back(make_end_frame(status));
    closed_ = true;
  }
  wake_all();
}

std::vector<FramePtr> Channel::read(std::size_t& pos, std::size_t max) const {
  std::lock_guard lock(mutex_);
  std::vector<FramePtr> out;
  pos = std::max(pos, first_);
  for (; pos - first_ < frames_.size() && out.size() < max; ++pos)
    out.push_back(frames_[pos - first_]);
  return out;
}

std::size_t Channel::size() const {
  std::lock_guard lock(mutex_);
  return first_ + frames_.size();
}

bool Channel::closed() const {
  std::lock_guard lock(mutex_);
  return closed_;
}

void Channel::listen(const std::shared_ptr<Listener>& l) {
  {
    std::lock_guard lock(mutex_);
    std::erase_if(listeners_, [](const auto& w) { return w.expired(); });
    listeners_.push_back(l);
  }
  l->wake();
}

void Channel::wake_all() {
  std::vector<std::shared_ptr<Listener>> live;
  {
    std::lock_guard lock(mutex_);
    for (const auto& w : listeners_)
      if (auto l = w.lock()) live.push_back(std::move(l));
  }
  for (const auto& l : live) l->wake();
}

std::shared_ptr<Channel> Hub::create(std::int64_t run_id) {
  std::lock_guard lock(mutex_);
  auto& c = channels_[run_id];
  if (!c) c = std::make_shared<Channel>(keep_frames_);
  return c;
}

std::shared_ptr<Channel> Hub::find(std::int64_t run_id) const {
  std::lock_guard lock(mutex_);
  auto it = channels_.find(run_id);
  return it == channels_.end() ? nullptr : it->second;
}

void Hub::erase(std::int64_t run_id) {
  std::lock_guard lock(mutex_);
  channels_.erase(run_id);
}

}  // namespace lass::server
