#include "body_model/cadence.h"

#include <cmath>

namespace magdot::body_model {
namespace {

// Stamps travel in nanoseconds: times this close are the same frame time.
constexpr double kSameTime_s = 1e-6;

}  // namespace

Cadence::Cadence(std::vector<std::string> joints, double max_wait_s)
    : joints_(std::move(joints)), max_wait_(max_wait_s) {}

void Cadence::reading(const std::string& joint, double t_s, uint64_t session, uint64_t seq, Clock::time_point now) {
  auto [it, fresh] = latest_t_.try_emplace(joint, t_s);
  if (!fresh) it->second = std::max(it->second, t_s);
  const Beat b{t_s, session, seq};
  if (!pace_came_) pace_came_ = now;  // the pacing joint's silence counts from the stream's start
  if (joint == joints_.front()) {
    pace_prev_ = pace_last_;
    pace_last_ = b;
    pace_came_ = now;
    quiet_.reset();
    if (after_last(b)) pending_.push_back({b, now});
    return;
  }
  if (!after_last(b) || (pace_last_ && t_s <= pace_last_->t_s + kSameTime_s)) return;
  if (!quiet_)
    quiet_ = Held{b, now};
  else if (t_s > quiet_->beat.t_s)
    quiet_->beat = b;
}

bool Cadence::after_last(const Beat& b) const {
  return !last_ || (b.t_s > last_->t_s + kSameTime_s && (b.session != last_->session || b.seq > last_->seq));
}

bool Cadence::complete(double t_s) const {
  for (const auto& j : joints_) {
    const auto it = latest_t_.find(j);
    if (it == latest_t_.end() || it->second < t_s - kSameTime_s) return false;
  }
  return true;
}

// The quiet pacing joint's frame numbers carried on by its frame period;
// before it has shown two frames, the reading's own numbers.
Beat Cadence::numbered_on(const Held& quiet) const {
  if (!pace_prev_ || !pace_last_ || pace_prev_->session != pace_last_->session || pace_last_->seq <= pace_prev_->seq ||
      pace_last_->t_s <= pace_prev_->t_s)
    return quiet.beat;
  const double period = (pace_last_->t_s - pace_prev_->t_s) / double(pace_last_->seq - pace_prev_->seq);
  const double frames = std::max(1.0, std::round((quiet.beat.t_s - pace_last_->t_s) / period));
  return {quiet.beat.t_s, pace_last_->session, pace_last_->seq + static_cast<uint64_t>(frames)};
}

std::optional<Beat> Cadence::due(Clock::time_point now) {
  while (!pending_.empty() && !after_last(pending_.front().beat)) pending_.pop_front();
  std::optional<Beat> out;
  if (!pending_.empty()) {
    const Held& h = pending_.front();
    if (complete(h.beat.t_s) || now - h.came > max_wait_ || pending_.size() > kMaxPending) {
      out = h.beat;
      pending_.pop_front();
    }
  } else if (quiet_ && now - quiet_->came > max_wait_ && now - *pace_came_ > kPacingQuiet) {
    const Beat b = numbered_on(*quiet_);
    quiet_.reset();
    if (after_last(b)) out = b;
  }
  if (out) last_ = out;
  return out;
}

void Cadence::restart() {
  latest_t_.clear();
  pending_.clear();
  last_.reset();
  pace_prev_.reset();
  pace_last_.reset();
  pace_came_.reset();
  quiet_.reset();
}

}  // namespace magdot::body_model
