#include "pipeline/pipeline.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "common/joint_angles.h"
#include "common/results_csv.h"
#include "pipeline/batch_tracking.h"
#include "pipeline/joint_refinement.h"
#include "tracking/constrained_residual.h"
#include "tracking/evaluation.h"
#include "tracking/sensor_turn_residual.h"

namespace magdot::pipeline {

TrackingStage::TrackingStage(const Rig& rig, const calibration::Calibration* cal, tracking::Method method,
                             tracking::LocalizerOptions options, EstimateSink sink,
                             tracking::SmoothingOptions smoothing)
    : rig_(cal ? cal->with_magnets(rig) : rig), sink_(std::move(sink)) {
  if (cal) skin_ = cal->joints;
  joints_.reserve(rig_.joints.size());  // the smoothers' sinks hold their track's address
  for (const auto& j : rig_.joints) {
    JointTrack& js = joints_.emplace_back();
    js.joint = &j;
    js.tracker = std::make_unique<tracking::JointTracker>(rig_, j, method, options);
    if (smoothing.mode != tracking::Smoothing::kNone)
      js.smoother = std::make_unique<tracking::JointSmoother>(
          j.dof, smoothing, [this, &js](double t, const tracking::JointEstimate& e) { emit(js, t, e); });
    if (!cal) continue;
    const auto p = cal->background_reference(j.proximal), d = cal->background_reference(j.distal);
    if (p && d) js.tracker->set_background_reference(*p, *d);
    const auto model = cal->joint_models.find(j.id);
    if (options.joint_model && method == tracking::Method::kJoint && model != cal->joint_models.end())
      js.tracker->set_kinematics(model->second);
  }
}

TrackingStage::~TrackingStage() = default;

PipelineCounts TrackingStage::counts() const {
  PipelineCounts c;
  c.frames = frames_;
  for (const auto& js : joints_) {
    c.proximal += js.counts.proximal;
    c.pairs += js.counts.pairs;
    c.unpaired += js.counts.unpaired;
    c.unsolved += js.counts.unsolved;
    c.flagged += js.counts.flagged;
    c.downweighted += js.counts.downweighted;
  }
  return c;
}

void TrackingStage::emit(JointTrack& js, double t_s, const tracking::JointEstimate& e) {
  if (js.held)
    js.held->push_back({js.frame, t_s, e});
  else
    sink_(*js.joint, t_s, e);
}

void TrackingStage::solve(JointTrack& js, const Prepared& p, const Prepared* before, const Prepared* after) {
  const Prepared* best = nullptr;
  for (const Prepared* d : {before, after})
    if (d && (!best || std::abs(d->t_s - p.t_s) < std::abs(best->t_s - p.t_s))) best = d;
  PipelineCounts& c = js.counts;
  if (!best || std::abs(best->t_s - p.t_s) > 0.5 * js.period) {
    ++c.unpaired;
    return;
  }
  ++c.pairs;
  auto e = js.tracker->update(p.readings, best->readings);
  if (!e) {
    ++c.unsolved;
    return;
  }
  if (pair_sink_) pair_sink_(*js.joint, p.t_s, p.readings, best->readings, *e);
  const auto skin = skin_.find(js.joint->id);
  if (skin != skin_.end()) {
    e->angles = skin->second.correct(*js.joint, e->joint_R, e->angles);
    e->sigma.sigma_theta_deg *= std::abs(skin->second.scale);
  }
  if (e->quality) ++c.flagged;
  if (!js.smoother) return emit(js, p.t_s, *e);
  const long before_push = js.smoother->downweighted();
  js.smoother->push(p.t_s, *e);
  c.downweighted += js.smoother->downweighted() - before_push;
}

void TrackingStage::feed(JointTrack& js, const UnitFrame& f, const std::vector<tracking::WeightedReading>& weighted) {
  const bool prox = js.joint->proximal == f.unit;
  if (!prox && js.joint->distal != f.unit) return;
  // Copied into storage of the track's own, which keeps its size from frame
  // to frame: swapped, never freed.
  Prepared& in = js.incoming;
  in.t_s = f.t_s;
  in.held = true;
  in.readings.assign(weighted.begin(), weighted.end());
  const Prepared* before = js.last_distal.held ? &js.last_distal : nullptr;
  if (prox) {
    ++js.counts.proximal;
    if (js.last_p_t >= 0 && f.t_s > js.last_p_t) js.period = std::min(js.period, f.t_s - js.last_p_t);
    js.last_p_t = f.t_s;
    if (js.pending.held) solve(js, js.pending, before, nullptr);
    // Frames come in time order: with a distal frame at or after this one's
    // time in hand, no later one can be nearer, so the pair is solved now
    // rather than at the next distal frame (a frame period of latency live).
    if (before && before->t_s >= f.t_s) {
      js.pending.held = false;
      solve(js, in, before, nullptr);
    } else {
      std::swap(js.pending, in);
    }
  } else {
    if (js.pending.held) {
      solve(js, js.pending, before, &in);
      js.pending.held = false;
    }
    std::swap(js.last_distal, in);
  }
}

void TrackingStage::feed(const UnitFrame& f) {
  ++frames_;
  bool weighed = false;
  for (auto& js : joints_) {
    if (js.joint->proximal != f.unit && js.joint->distal != f.unit) continue;
    if (!weighed) tracking::weigh_readings(*rig_.find_unit(f.unit), f, weighted_), weighed = true;
    feed(js, f, weighted_);
  }
}

void TrackingStage::feed(size_t joint, const UnitFrame& f, bool count) {
  if (count) ++frames_;
  tracking::weigh_readings(*rig_.find_unit(f.unit), f, weighted_);
  feed(joints_.at(joint), f, weighted_);
}

void TrackingStage::feed(size_t joint, const UnitFrame* frames, const std::vector<tracking::WeightedReading>* weighted,
                         size_t n, Held& held) {
  JointTrack& js = joints_.at(joint);
  held.clear();
  js.held = &held;
  for (size_t i = 0; i < n; ++i) {
    js.frame = i;
    feed(js, frames[i], weighted[i]);
  }
  js.held = nullptr;
}

void TrackingStage::send(std::vector<Held>& held, size_t n) {
  frames_ += static_cast<long>(n);
  std::vector<size_t>& next = merge_;
  next.assign(joints_.size(), 0);
  for (size_t i = 0; i < n; ++i)
    for (size_t k = 0; k < joints_.size(); ++k)
      while (next[k] < held[k].size() && held[k][next[k]].frame == i) {
        const HeldEstimate& m = held[k][next[k]++];
        sink_(*joints_[k].joint, m.t_s, m.e);
      }
  for (Held& h : held) h.clear();
}

void TrackingStage::finish() {
  for (auto& js : joints_) {
    if (js.pending.held) {
      solve(js, js.pending, js.last_distal.held ? &js.last_distal : nullptr, nullptr);
      js.pending.held = false;
    }
    if (js.smoother) js.smoother->finish();
  }
}

Pipeline::Pipeline(const Rig& rig, const calibration::Calibration* cal, tracking::Method method,
                   tracking::LocalizerOptions options, tracking::SmoothingOptions smoothing)
    : rig_(cal ? cal->with_magnets(rig) : rig), cal_(cal), corrector_(rig, cal), method_(method), options_(options),
      smoothing_(smoothing) {
  if (cal) cal->check_against(rig);
  tracking::check_motion_noise_schedule(smoothing_);
}

PipelineCounts Pipeline::track(FrameSource& source, const EstimateSink& sink,
                               const std::function<void(double)>& progress) {
  TrackingStage stage(rig_, cal_, method_, options_, sink);
  if (pair_sink_) stage.on_pair(pair_sink_);
  // A pair sink is called as the pairs are solved, so on one thread.
  if (threads_ <= 1 || rig_.joints.size() <= 1 || pair_sink_) {
    UnitFrame f;
    while (source.next(f)) {
      corrector_.apply(f);
      stage.feed(f);
      if (progress && stage.counts().frames % 2048 == 0) progress(source.progress());
    }
  } else {
    BatchTracking(source, corrector_, rig_, stage).run(threads_, progress);
  }
  stage.finish();
  return stage.counts();
}

PipelineCounts Pipeline::track(const std::string& recording, const EstimateSink& sink,
                               const std::function<void(double)>& progress) {
  RawRecordingReader reader(recording, &rig_);
  return track(reader, sink, progress);
}

PipelineCounts Pipeline::replay(const std::string& recording, const std::string& angles_out,
                                const std::function<void(double)>& progress) {
  RawRecordingReader reader(recording, &rig_);
  return replay(reader, angles_out, progress);
}

PipelineCounts Pipeline::replay(FrameSource& source, const std::string& angles_out,
                                const std::function<void(double)>& progress) {
  AnglesCsvWriter out(angles_out);
  motion_noise_.clear();
  auto write = [&](const Joint& j, double t, const tracking::JointEstimate& e) {
    out.row(t, j.id, j.dof, e.angles.theta_deg, e.angles.phi_deg, e.sigma.sigma_theta_deg, e.sigma.sigma_phi_deg,
            e.quality, e.chi2_per_dof, e.field_mismatch_uT);
  };
  if (smoothing_.mode == tracking::Smoothing::kNone) {
    const PipelineCounts c = track(source, write, progress);
    out.close();
    return c;
  }
  // Every estimate is held (what the filter reads of it, and the field
  // mismatch), each joint's motion noise found, then each joint filtered
  // and the rows written in the order they came.
  struct Held {
    const Joint* joint;
    tracking::AngleMeasurement m;
    double field_mismatch_uT;
  };
  std::vector<Held> held;
  PipelineCounts c = track(
      source,
      [&](const Joint& j, double t, const tracking::JointEstimate& e) {
        // j is the stage's own rig's, gone after track().
        held.push_back({rig_.find_joint(j.id), tracking::measurement_of(t, e), e.field_mismatch_uT});
      },
      progress);
  for (const auto& j : rig_.joints) {
    std::vector<size_t> rows;
    std::vector<tracking::AngleMeasurement> ms;
    for (size_t i = 0; i < held.size(); ++i)
      if (held[i].joint == &j) rows.push_back(i), ms.push_back(held[i].m);
    if (rows.empty()) continue;
    tracking::SmoothingOptions o = smoothing_;
    if (o.motion_noise_window_s > 0 && !(o.motion_noise > 0)) {
      o.motion_noise_schedule = tracking::estimate_motion_noise_schedule(ms, j.dof, o.motion_noise_window_s);
      motion_noise_[j.id] = o.motion_noise_schedule;
    } else {
      if (!(o.motion_noise > 0)) o.motion_noise = tracking::estimate_motion_noise(ms, j.dof);
      motion_noise_[j.id] = {o.motion_noise};
    }
    size_t next = 0;
    tracking::JointSmoother smoother(j.dof, o, [&](double, const tracking::JointEstimate& e) {
      Held& h = held[rows[next++]];
      h.m.angles = e.angles;
      h.m.sigma_theta_deg = e.sigma.sigma_theta_deg;
      h.m.sigma_phi_deg = e.sigma.sigma_phi_deg;
    });
    for (const auto& m : ms) smoother.push(m.t_s, tracking::estimate_of(m));
    smoother.finish();
    c.downweighted += smoother.downweighted();
  }
  for (const Held& h : held)
    out.row(h.m.t_s, h.joint->id, h.joint->dof, h.m.angles.theta_deg, h.m.angles.phi_deg, h.m.sigma_theta_deg,
            h.m.sigma_phi_deg, h.m.quality, h.m.chi2_per_dof, h.field_mismatch_uT);
  out.close();
  return c;
}

PipelineCounts Pipeline::localize(FrameSource& reader, const std::string& poses_out,
                                  const std::function<void(double)>& progress) {
  CsvWriter out(poses_out, {"t_s", "observer", "target", "x_mm", "y_mm", "z_mm", "mx", "my", "mz",
                            "moment_Am2", "residual_uT", "chi2_per_dof", "iterations", "sigma_x_mm", "sigma_y_mm",
                            "sigma_z_mm"});
  // One localiser per (observer, target) pair of every joint.
  std::map<std::string, std::vector<std::pair<const Unit*, tracking::MagnetLocalizer>>> locs;
  for (const auto& j : rig_.joints) {
    const Unit* p = rig_.find_unit(j.proximal);
    const Unit* d = rig_.find_unit(j.distal);
    locs[p->id].emplace_back(d, tracking::MagnetLocalizer(d->magnet, options_));
    locs[d->id].emplace_back(p, tracking::MagnetLocalizer(p->magnet, options_));
  }
  PipelineCounts c;
  UnitFrame f;
  while (reader.next(f)) {
    ++c.frames;
    auto it = locs.find(f.unit);
    if (it == locs.end()) continue;
    const std::string unit = f.unit;
    corrector_.apply(f);
    const auto readings = tracking::weigh_readings(*rig_.find_unit(unit), f);
    for (auto& [target, loc] : it->second) {
      const auto e = loc.solve(readings);
      if (!e) {
        ++c.unsolved;
        continue;
      }
      out.num(f.t_s, 6).str(unit).str(target->id);
      for (int i = 0; i < 3; ++i) out.num(e->position_mm[i], 4);
      for (int i = 0; i < 3; ++i) out.num(e->moment_dir[i], 6);
      out.num(e->moment_Am2, 5).num(e->residual_uT, 4).num(e->dof > 0 ? e->chi2 / e->dof : 0.0, 3).integer(e->iterations);
      for (int i = 0; i < 3; ++i) out.num(std::sqrt(std::max(0.0, e->position_cov_mm2(i, i))), 4);
      out.end_row();
      ++c.poses;
    }
    if (progress && c.frames % 2048 == 0) progress(reader.progress());
  }
  out.close();
  return c;
}

namespace {
// The two holds' estimates of a joint, tracked with `cal`.
struct HeldEstimates {
  tracking::ErrorStats zero, landmark;  // used here for their means
  std::vector<Eigen::Matrix3d> zero_R, landmark_R;
};

HeldEstimates track_holds(const Rig& rig, const calibration::Calibration& cal, const std::string& recording,
                          const std::string& joint, const SkinHolds& h, tracking::Method method) {
  HeldEstimates held;
  Pipeline p(rig, &cal, method, {});
  p.track(
      recording,
      [&](const Joint& j, double t, const tracking::JointEstimate& e) {
        if (j.id != joint) return;
        if (t >= h.zero_t0 && t <= h.zero_t1) held.zero.add(e.angles.theta_deg), held.zero_R.push_back(e.joint_R);
        if (t >= h.landmark_t0 && t <= h.landmark_t1)
          held.landmark.add(e.angles.theta_deg), held.landmark_R.push_back(e.joint_R);
      },
      {});
  if (held.zero.n < 5)
    fail(recording, 0, "--zero", "only " + std::to_string(held.zero.n) + " estimates of '" + joint + "' in the window");
  if (held.landmark.n < 5)
    fail(recording, 0, "--landmark",
         "only " + std::to_string(held.landmark.n) + " estimates of '" + joint + "' in the window");
  return held;
}
}  // namespace

SkinFit fit_skin(const Rig& rig, const calibration::Calibration& cal, const std::string& recording,
                 const std::string& joint, const SkinHolds& h, tracking::Method method) {
  const Joint* jt = rig.find_joint(joint);
  if (!jt) fail(rig.source, 0, "--joint", "unknown joint '" + joint + "'");
  if (!(h.zero_t1 > h.zero_t0)) fail("", 0, "--zero", "the window must end after it starts");
  if (!(h.landmark_t1 > h.landmark_t0)) fail("", 0, "--landmark", "the window must end after it starts");
  if (h.landmark_phi_deg && jt->dof == 1)
    fail("", 0, "--landmark", "joint '" + joint + "' is a hinge: its landmark has no φ (T2:T3:DEG)");
  calibration::Calibration without = cal;
  without.joints.erase(joint);  // fit on the raw tracker output
  HeldEstimates held = track_holds(rig, without, recording, joint, h, method);
  SkinFit fit;
  calibration::SkinCorrection& c = fit.skin;
  double held_deg = held.landmark.mean();
  c.zero_deg = held.zero.mean();
  if (jt->dof == 2) {
    // The unit's mounting from the zero hold (calibration_file.h), and the
    // landmark's angles with it taken off.
    const Eigen::Matrix3d rest = default_geometry(rig).at(joint).relative_pose({0.0, 0.0}).R;
    c.mount_R = rest.transpose() * mean_rotation(held.zero_R);
    // A skin turn goes with the bone's elevation, and B carries the
    // mounting: the bone's limb axis in S2 is the rig's taken back through
    // it. The holds are tracked again with that axis, whose turn at the zero
    // hold moved the mounting found by s times its tilt.
    const auto model = without.joint_models.find(joint);
    if (method == tracking::Method::kJoint && model != without.joint_models.end() && model->second.skin_turn != 0.0) {
      JointKinematics k = model->second;
      k.limb_axis_s2 = (c.mount_R->transpose() * jt->limb_axis()).normalized();
      without.joint_models[joint] = k;
      fit.model = k;
      held = track_holds(rig, without, recording, joint, h, method);
      c.mount_R = rest.transpose() * mean_rotation(held.zero_R);
    }
    c.zero_deg = 0.0;
    double theta = 0.0;
    Eigen::Vector2d phi = Eigen::Vector2d::Zero();
    for (const auto& R : held.landmark_R) {
      const Angles a = joint_angles(*jt, R * c.mount_R->transpose());
      theta += a.theta_deg;
      phi += Eigen::Vector2d(std::cos(deg2rad(a.phi_deg)), std::sin(deg2rad(a.phi_deg)));
    }
    held_deg = theta / static_cast<double>(held.landmark_R.size());
    if (h.landmark_phi_deg) {
      c.landmark_phi_deg = *h.landmark_phi_deg;
      c.phi_zero_deg = wrap_deg(rad2deg(std::atan2(phi.y(), phi.x())) - *h.landmark_phi_deg);
    }
  }
  const double span = held_deg - c.zero_deg;
  if (std::abs(span) < 5.0 || std::abs(h.landmark_deg) < 5.0)
    fail(recording, 0, "--landmark", "the landmark hold is within 5° of the zero hold: no scale can be fitted");
  c.scale = h.landmark_deg / span;
  c.landmark_deg = h.landmark_deg;
  if (!(c.scale > 0.5 && c.scale < 2.0))
    fail(recording, 0, "--landmark", "implausible scale " + std::to_string(c.scale) + ": check the landmark angle and windows");
  return fit;
}

namespace {
void apply_magnets(const Joint& joint, const tracking::MagnetFit& fit, calibration::Calibration& cal) {
  for (const auto& [id, m] : {std::pair{joint.proximal, fit.proximal}, std::pair{joint.distal, fit.distal}}) {
    cal.units[id].magnet_moment_Am2 = m.moment();
    cal.units[id].magnet_position_mm = m.position_mm;
  }
}
// The sensors' turns the magnets' fit found, taken off each one's iron map
// (fit_joint keeps turns only for units that have one).
void apply_turns(const Joint& joint, const tracking::MagnetFit& fit, calibration::Calibration& cal) {
  for (const auto& [id, turns] :
       {std::pair{joint.proximal, &fit.proximal_turns}, std::pair{joint.distal, &fit.distal_turns}}) {
    auto& soft = cal.units[id].soft_iron;
    for (size_t s = 0; s < turns->size(); ++s) soft.value()[s] = tracking::turned_back(soft.value()[s], (*turns)[s]);
  }
}
}  // namespace

JointCalibration fit_joint(const Rig& rig, const calibration::Calibration& cal, const std::string& recording,
                           const std::string& joint, double t0, double t1, bool magnets) {
  const Joint* j = rig.find_joint(joint);
  if (!j) fail(rig.source, 0, "--joint", "unknown joint '" + joint + "'");
  if (!(t1 > t0)) fail("", 0, "--to", "the window must end after it starts");
  calibration::Calibration free = cal;
  free.joint_models.erase(joint);  // fit on the free solve's poses
  constexpr uint32_t kDoubtful = tracking::kQualityResidual | tracking::kQualitySaturated | tracking::kQualityInterference;
  auto in_window = [&](const Joint& jj, double t, const tracking::JointEstimate& e, uint32_t doubtful) {
    return jj.id == joint && t >= t0 && t <= t1 && !(e.quality & doubtful) && e.sigma.observable;
  };
  JointCalibration out;
  if (magnets) {
    constexpr uint32_t kMagnetDoubtful = tracking::kQualitySaturated;
    for (const std::string& u : {j->proximal, j->distal}) {
      free.units[u].magnet_moment_Am2.reset();
      free.units[u].magnet_position_mm.reset();
    }
    std::vector<tracking::PairedFrame> pairs;
    Pipeline p(rig, &free, tracking::Method::kJoint, {});
    p.on_pair([&](const Joint& jj, double t, const std::vector<tracking::WeightedReading>& a,
                  const std::vector<tracking::WeightedReading>& b, const tracking::JointEstimate& e) {
      // Frames off the rig's magnets by their residual, or whose backgrounds
      // disagree for it, are what the fit is for.
      if (!in_window(jj, t, e, kMagnetDoubtful)) return;
      pairs.push_back({a, b, e.s2_in_s1, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), e.chi2_per_dof,
                       tracking::active_axes(a) + tracking::active_axes(b) - 12});
    });
    p.track(recording, [](const Joint&, double, const tracking::JointEstimate&) {}, {});
    calibration::check_joint_frames(*j, pairs.size(), recording);
    out.magnets = tracking::fit_magnets(*rig.find_unit(j->proximal), *rig.find_unit(j->distal), pairs,
                                        tracking::LocalizerOptions{}.field, true);
    apply_magnets(*j, *out.magnets, free);
    // A unit without an iron map has nothing to take its turns off.
    if (!free.units[j->proximal].soft_iron) out.magnets->proximal_turns.clear();
    if (!free.units[j->distal].soft_iron) out.magnets->distal_turns.clear();
    apply_turns(*j, *out.magnets, free);
    free.check_against(rig);  // a fitted magnet far off the rig's is refused, naming the unit
  }
  Pipeline p(rig, &free, tracking::Method::kJoint, {});
  std::vector<calibration::PoseSample> poses;
  std::vector<ReadingPair> readings;
  p.on_pair([&](const Joint& jj, double t, const std::vector<tracking::WeightedReading>& a,
                const std::vector<tracking::WeightedReading>& b, const tracking::JointEstimate& e) {
    if (!in_window(jj, t, e, kDoubtful)) return;
    poses.push_back({t, e.s2_in_s1, e.sigma.covariance.topLeftCorner<6, 6>()});
    readings.emplace_back(a, b);
  });
  p.track(recording, [](const Joint&, double, const tracking::JointEstimate&) {}, {});
  const JointGeometry nominal = default_geometry(rig).at(joint);
  out.kinematics = calibration::fit_joint_kinematics(*j, nominal, poses, recording);
  const auto pr = free.background_reference(j->proximal), ds = free.background_reference(j->distal);
  std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> reference;
  if (pr && ds) reference = std::pair{*pr, *ds};
  // A ball joint's centre alone fits its poses within 0.1-0.2 mm, and on the
  // readings it moves to take up the magnets' errors instead (the shoulder's
  // φ with the rig's magnets 1.02 -> 1.40°); its skin turn, which the poses
  // show only through the centre's small motion in S2, is refined with it.
  const Rig with = free.with_magnets(rig);
  if (j->dof == 1 || out.kinematics.model.skin_turn != 0.0) {
    const JointRefinement r = refine_joint(with, *j, out.kinematics.model, readings, reference);
    out.kinematics.model = r.model;
    out.kinematics.refined_chi2 = std::pair{r.chi2_before, r.chi2_after};
    calibration::place_against_nominal(out.kinematics, nominal);
  }
  // A hinge's magnets and kinematics are then fitted together
  // (tracking/magnet_calibration.h: the joint bundle). A ball joint's are
  // not: its three rotations a frame leave the magnets' errors and its
  // centres' and turn's closer to one another, and on
  // shoulder_random_real_skin (five seeds) the smoother's worse angle was
  // worse in four with the bundle than without (docs/calibration.md).
  if (magnets && j->dof == 1) {
    // Every frame's constrained solve is the bundle's start.
    tracking::JointTracker tracker(with, *j, tracking::Method::kJoint);
    if (reference) tracker.set_background_reference(reference->first, reference->second);
    tracker.set_kinematics(out.kinematics.model);
    const int params = tracking::constrained_parameters(out.kinematics.model) + (reference ? 3 : 6);
    std::vector<tracking::PairedFrame> pairs;
    for (const auto& [a, b] : readings)
      if (const auto e = tracker.update(a, b))
        pairs.push_back({a, b, e->s2_in_s1, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), e->chi2_per_dof,
                         tracking::active_axes(a) + tracking::active_axes(b) - params});
    calibration::check_joint_frames(*j, pairs.size(), recording);
    const tracking::JointBundle bundle = tracking::fit_joint_bundle(
        *rig.find_unit(j->proximal), *rig.find_unit(j->distal), with.find_unit(j->proximal)->magnet,
        with.find_unit(j->distal)->magnet, out.kinematics.model, pairs, reference, tracking::LocalizerOptions{}.field);
    out.joint_magnets = bundle.magnets;
    out.kinematics.model = bundle.model;
    calibration::place_against_nominal(out.kinematics, nominal);
    apply_magnets(*j, bundle.magnets, free);
    free.check_against(rig);
  }
  return out;
}

void apply(const Joint& joint, const JointCalibration& jc, calibration::Calibration& cal) {
  cal.joint_models[joint.id] = jc.kinematics.model;
  if (const auto& m = jc.joint_magnets ? jc.joint_magnets : jc.magnets) apply_magnets(joint, *m, cal);
  if (jc.magnets) apply_turns(joint, *jc.magnets, cal);
}

std::string format_counts(const PipelineCounts& c) {
  char buf[256];
  if (c.poses > 0 || c.pairs + c.unpaired == 0)
    std::snprintf(buf, sizeof buf, "%ld unit frames, %ld poses, %ld unsolved", c.frames, c.poses, c.unsolved);
  else
    std::snprintf(buf, sizeof buf, "%ld unit frames, %ld pairs, %ld unpaired, %ld unsolved, %ld flagged", c.frames,
                  c.pairs, c.unpaired, c.unsolved, c.flagged);
  std::string s = buf;
  if (c.downweighted) s += ", " + std::to_string(c.downweighted) + " down-weighted by the motion filter";
  return s;
}

std::string summary_line(const std::string& verb, const PipelineCounts& c) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s: received=%ld proximal=%ld pairs=%ld unpaired=%ld unsolved=%ld flagged=%ld poses=%ld",
                verb.c_str(), c.frames, c.proximal, c.pairs, c.unpaired, c.unsolved, c.flagged, c.poses);
  return buf;
}

}  // namespace magdot::pipeline
