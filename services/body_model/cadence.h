#pragma once
// When a skeleton goes out, and its number. One skeleton per frame of the
// pacing joint (the rig's first joint), at that frame's time and numbered
// by that frame's session and sequence number (its proximal unit's): a
// subscriber counts the skeletons it missed by the gaps, and a restarted
// body model numbers on where the stream is. A beat goes out once every
// joint has a reading at or after its time, or `max_wait_s` after it came.
// Once the pacing joint has been silent for kPacingQuiet, the newest of the
// other joints' readings makes a beat every max_wait_s, numbered on by the
// pacing joint's frame period, so one joint gone quiet does not stop the
// stream.
#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace magdot::body_model {

struct Beat {
  double t_s = 0.0;
  uint64_t session = 0, seq = 0;
};

class Cadence {
 public:
  using Clock = std::chrono::steady_clock;
  // Beats held for joints that have not caught up, at most: beyond, the
  // oldest goes out as it is.
  static constexpr size_t kMaxPending = 64;
  // How long the pacing joint may be silent before it is taken for quiet:
  // longer than its angles were seen to come after the others' (over 0.1 s,
  // under 0.5 s: the body at full speed on two cores), so a pacing joint
  // that is only late still makes its own beats, where taking it for quiet
  // passes them over.
  static constexpr std::chrono::milliseconds kPacingQuiet{500};

  // `joints` in the rig's order; joints[0] paces. Not empty.
  Cadence(std::vector<std::string> joints, double max_wait_s);

  // A reading the skeleton took (in time order per joint).
  void reading(const std::string& joint, double t_s, uint64_t session, uint64_t seq, Clock::time_point now);
  // The next beat due, taken; nullopt when none is.
  std::optional<Beat> due(Clock::time_point now);
  // Forgets everything: the source started a new session.
  void restart();

 private:
  struct Held {
    Beat beat;
    Clock::time_point came;
  };
  bool after_last(const Beat& b) const;
  bool complete(double t_s) const;
  Beat numbered_on(const Held& quiet) const;

  std::vector<std::string> joints_;
  std::chrono::duration<double> max_wait_;
  std::map<std::string, double> latest_t_;
  std::deque<Held> pending_;
  std::optional<Beat> last_;                   // the last beat given out
  std::optional<Beat> pace_prev_, pace_last_;  // the pacing joint's two newest frames
  std::optional<Clock::time_point> pace_came_;  // when its newest came (or the stream's first reading)
  std::optional<Held> quiet_;                  // the newest other reading past the pacing joint's
};

}  // namespace magdot::body_model
