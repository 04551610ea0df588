#pragma once
// The offline pipeline of `magdot localize` and `magdot replay`: recording →
// calibration → weighting → pairing → tracking, one process, deterministic.
// It chains the stage libraries exactly as the services do.
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "common/calibration_file.h"
#include "calibration/frame_corrector.h"
#include "calibration/joint_fit.h"
#include "common/csv.h"
#include "common/recording.h"
#include "common/rig.h"
#include "tracking/joint_tracker.h"
#include "tracking/magnet_calibration.h"
#include "tracking/motion_filter.h"

namespace magdot::pipeline {

struct PipelineCounts {
  long frames = 0;      // unit frames read (or received)
  long proximal = 0;    // of which a joint's proximal unit's: each gives an estimate, or is unpaired or unsolved
  long pairs = 0;       // proximal frames paired with a distal frame
  long unpaired = 0;    // proximal frames with no distal frame within half a period
  long unsolved = 0;    // pairs the tracker could not solve
  long flagged = 0;     // estimates with a quality flag
  long poses = 0;       // magnet poses written (localize)
  long downweighted = 0;  // estimates the motion filter down-weighted as outliers
};

using EstimateSink = std::function<void(const Joint&, double t_s, const tracking::JointEstimate&)>;
// Each solved pair's readings with its estimate (joint calibration collects them).
using PairSink = std::function<void(const Joint&, double t_s, const std::vector<tracking::WeightedReading>& proximal,
                                    const std::vector<tracking::WeightedReading>& distal,
                                    const tracking::JointEstimate&)>;

// The tracking stage over calibrated unit frames in time order, as the
// offline pipeline reads them and the tracking service receives them: each
// proximal frame is paired with the nearer of the distal frames around it,
// within half a period; every joint is tracked, the skin correction applied,
// and each estimate goes to the sink at the proximal frame's time. Anything
// that gives no estimate is counted. With `smoothing`, each joint's
// estimates pass through its motion filter (tracking/motion_filter.h) first,
// with the filter's one motion noise for every joint.
class TrackingStage {
 public:
  TrackingStage(const Rig& rig, const calibration::Calibration* cal, tracking::Method method,
                tracking::LocalizerOptions options, EstimateSink sink, tracking::SmoothingOptions smoothing = {});
  ~TrackingStage();
  void feed(const UnitFrame& calibrated);
  // One joint's share of a frame (`joint`: its index in the rig), for a
  // caller that keeps each joint's two streams in time order apart, so a
  // joint waits for no other's units (the tracking service). `count`: the
  // frame is counted here; a frame of units shared by joints, by one of them.
  void feed(size_t joint, const UnitFrame& calibrated, bool count);
  void on_pair(PairSink s) { pair_sink_ = std::move(s); }

  // For a caller that tracks batches of weighed frames in time order on
  // several threads (BatchTracking): one joint's estimates of a batch, each
  // with the index of the frame that gave it.
  struct HeldEstimate {
    size_t frame;
    double t_s;
    tracking::JointEstimate e;
  };
  using Held = std::vector<HeldEstimate>;
  // Joint `joint` (its index in the rig) through frames [0, n) of a batch
  // (`weighted[i]`: frame i weighed), on any thread, one at a time a joint,
  // the batches in order; its estimates replace `held`'s.
  void feed(size_t joint, const UnitFrame* frames, const std::vector<tracking::WeightedReading>* weighted, size_t n,
            Held& held);
  // A batch of n frames, every joint through it: its estimates (`held`, by
  // joint) to the sink in the order feed() gives them, frame by frame.
  void send(std::vector<Held>& held, size_t n);
  // Solves the frames still waiting for a later partner frame.
  void finish();
  PipelineCounts counts() const;

 private:
  struct Prepared {
    double t_s = 0;
    bool held = false;  // its storage is kept when it is done with
    std::vector<tracking::WeightedReading> readings;
  };
  struct JointTrack {
    const Joint* joint = nullptr;
    std::unique_ptr<tracking::JointTracker> tracker;
    std::unique_ptr<tracking::JointSmoother> smoother;  // with smoothing only
    Prepared pending, last_distal, incoming;
    double period = 1.0;  // shortest frame interval seen, for the pairing window
    double last_p_t = -1;
    PipelineCounts counts;  // this joint's share (all but frames)
    Held* held = nullptr;   // where its estimates go while a batch is tracked (else the sink)
    size_t frame = 0;       // the batch frame at hand
  };
  // One weighted frame for one joint.
  void feed(JointTrack& js, const UnitFrame& f, const std::vector<tracking::WeightedReading>& weighted);
  void solve(JointTrack& js, const Prepared& p, const Prepared* before, const Prepared* after);
  void emit(JointTrack& js, double t_s, const tracking::JointEstimate& e);

  const Rig rig_;  // with the calibration's magnets
  std::map<std::string, calibration::SkinCorrection> skin_;
  EstimateSink sink_;
  PairSink pair_sink_;
  std::vector<JointTrack> joints_;
  long frames_ = 0;
  std::vector<tracking::WeightedReading> weighted_;  // feed()'s, reused
  std::vector<size_t> merge_;                        // send()'s, reused
};

class Pipeline {
 public:
  // `smoothing` is replay's: with a motion noise of 0, each joint's is its
  // maximum-likelihood estimate from the whole recording, or from each
  // window of motion_noise_window_s (motion_noise()).
  Pipeline(const Rig& rig, const calibration::Calibration* cal, tracking::Method method,
           tracking::LocalizerOptions options, tracking::SmoothingOptions smoothing = {});
  // Tracks every joint of the frames of `source`: each estimate, at the
  // proximal frame's time, goes to `sink` (skin correction applied when
  // calibrated).
  PipelineCounts track(FrameSource& source, const EstimateSink& sink, const std::function<void(double)>& progress);
  // Tracks every joint, writing the angles CSV (SPEC §4).
  PipelineCounts replay(FrameSource& source, const std::string& angles_out, const std::function<void(double)>& progress);
  // Localises every partner magnet in every frame, writing the poses CSV.
  PipelineCounts localize(FrameSource& source, const std::string& poses_out,
                          const std::function<void(double)>& progress);
  // The same of a raw recording (CSV).
  PipelineCounts track(const std::string& recording, const EstimateSink& sink,
                       const std::function<void(double)>& progress);
  PipelineCounts replay(const std::string& recording, const std::string& angles_out,
                        const std::function<void(double)>& progress);
  // Per joint, the motion noise (deg²/s³) the last replay's filter used:
  // one value, or one per window.
  const std::map<std::string, std::vector<double>>& motion_noise() const { return motion_noise_; }
  // Every later track() also gives each solved pair to `s`.
  void on_pair(PairSink s) { pair_sink_ = std::move(s); }
  // Joints tracked on `n` threads (1: on this one); the output is the same.
  void set_threads(size_t n) { threads_ = n; }

 private:
  const Rig rig_;  // with the calibration's magnets
  PairSink pair_sink_;
  const calibration::Calibration* cal_;
  calibration::FrameCorrector corrector_;
  tracking::Method method_;
  tracking::LocalizerOptions options_;
  tracking::SmoothingOptions smoothing_;
  std::map<std::string, std::vector<double>> motion_noise_;
  size_t threads_ = 1;
};

std::string format_counts(const PipelineCounts& c);
// The same as the machine-readable summary line of `magdot replay` and
// `localize`, in the services' form: "<verb>: received=N proximal=N pairs=N
// unpaired=N unsolved=N flagged=N poses=N".
std::string summary_line(const std::string& verb, const PipelineCounts& c);

// Skin calibration (Sec. 3.5.2): tracks `joint` through a recording with a
// hold at the zero pose over [zero_t0, zero_t1] and a hold at `landmark_deg`
// over [landmark_t0, landmark_t1]; returns the bias and scale that map the
// two held θ onto 0 and the landmark; for a 2-DoF joint the unit's mounting
// from the zero hold instead of the bias, and with `landmark_phi_deg` φ's
// offset at the landmark (calibration_file.h); for a ball joint whose model
// holds a skin turn, the model with the bone's limb axis (SkinFit). Throws
// Error naming the option when a window holds too few estimates or the
// holds are too close.
struct SkinHolds {
  double zero_t0, zero_t1, landmark_t0, landmark_t1, landmark_deg;
  std::optional<double> landmark_phi_deg = std::nullopt;
};
struct SkinFit {
  calibration::SkinCorrection skin;
  // A ball joint whose model holds a skin turn: the model with its limb axis
  // the bone's (the rig's taken back through the unit's mounting), which
  // the turn's θ follows.
  std::optional<JointKinematics> model;
};
SkinFit fit_skin(const Rig& rig, const calibration::Calibration& cal, const std::string& recording,
                 const std::string& joint, const SkinHolds& holds, tracking::Method method = tracking::Method::kJoint);

// Joint calibration: tracks `joint` through [t0, t1] of a recording of its
// free motion with the free per-frame solve (any model of the joint in
// `cal` left out). With `magnets`, both units' magnets and their sensors'
// turns are fitted first to the unflagged pairs
// (tracking/magnet_calibration.h) and the joint tracked again with them (the
// turns taken off the units' iron maps, where they have them). Its kinematics are fitted to the unflagged frames' poses
// (calibration/joint_fit.h) and refined on their readings
// (joint_refinement.h); a hinge's are then fitted with its magnets together
// (the joint bundle, tracking/magnet_calibration.h). Throws Error naming the
// option when the motion does not excite the model, or the unit when a
// fitted magnet is not the rig's.
struct JointCalibration {
  calibration::JointFit kinematics;
  std::optional<tracking::MagnetFit> magnets;        // the free bundle's (magnet_calibration.h)
  std::optional<tracking::MagnetFit> joint_magnets;  // a hinge's joint bundle's after it: then those kept
};
JointCalibration fit_joint(const Rig& rig, const calibration::Calibration& cal, const std::string& recording,
                           const std::string& joint, double t0, double t1, bool magnets = false);
// The calibration with a joint calibration's results in it: the model, the
// magnets kept and the sensors' turns on the iron maps.
void apply(const Joint& joint, const JointCalibration& jc, calibration::Calibration& cal);

}  // namespace magdot::pipeline
