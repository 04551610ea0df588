// magdot export --format bvh|mot|urdf: a body's motion (a joint angles CSV
// or a recorded skeleton) for animation and biomechanics tools, or the
// body's robot model for ROS 2 (docs/formats.md).
#include <cstdio>
#include <filesystem>

#include "common/atomic_file.h"
#include "common/error.h"
#include "common/kinematics.h"
#include "common/rig.h"
#include "export/bvh.h"
#include "export/mot.h"
#include "export/motion.h"
#include "ros2/robot_model.h"
#include "ros2/urdf.h"
#include "verbs.h"

namespace magdot::cli {
namespace {

struct ExportOpts {
  std::string format, rig, input, out, name;
};

void run_export(const ExportOpts& o) {
  const Rig rig = load_rig(o.rig);
  const Body body = build_body(rig, default_geometry(rig));
  const std::string name = !o.name.empty() ? o.name : std::filesystem::path(o.rig).stem().string();
  std::string text, summary;
  if (o.format == "urdf") {
    if (!o.input.empty()) fail("", 0, "--input", "not taken by --format urdf (the model alone)");
    text = ros2::urdf(ros2::robot_model(rig, body, name));
  } else {
    if (o.input.empty()) fail("", 0, "--input", "required by --format " + o.format);
    const exporting::Motion m = exporting::read_motion(rig, body, o.input);
    if (m.skipped_frames > 0)
      std::fprintf(stderr, "magdot export: %ld frames before every joint had a row left out\n", m.skipped_frames);
    if (m.held_values > 0)
      std::fprintf(stderr, "magdot export: %ld joint values held from the joint's previous row\n", m.held_values);
    text = o.format == "bvh" ? exporting::bvh(body, m, exporting::frame_time(m, o.input))
                             : exporting::mot(rig, body, m, name);
    char b[96];
    std::snprintf(b, sizeof b, ": %zu frames, %.3f s to %.3f s", m.frames.size(), m.frames.front().t_s, m.frames.back().t_s);
    summary = b;
  }
  AtomicFile f(o.out);
  f.write(text);
  f.commit();
  std::fprintf(stderr, "magdot export: wrote %s (%s%s)\n", o.out.c_str(), o.format.c_str(), summary.c_str());
}

}  // namespace

void add_export_verb(CLI::App& app) {
  auto o = std::make_shared<ExportOpts>();
  auto* c = app.add_subcommand("export", "A body's motion as BVH or OpenSim .mot, or its URDF (docs/formats.md)");
  c->add_option("--format", o->format, "bvh (animation), mot (OpenSim motion) or urdf (the robot model alone)")
      ->required()
      ->check(CLI::IsMember({"bvh", "mot", "urdf"}));
  c->add_option("--rig", o->rig, "Rig YAML file with a body section (config/rigs/body.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("--input", o->input, "Joint angles CSV (magdot replay, magdot echo magdot/joint_angles) "
                                     "or recorded skeleton CSV (magdot echo magdot/skeleton)")
      ->check(CLI::ExistingFile);
  c->add_option("--out", o->out, "Output file")->required();
  c->add_option("--name", o->name, "Name of the motion (.mot) or robot (URDF) (default: the rig file's name)");
  c->callback([o] { run_export(*o); });
}

}  // namespace magdot::cli
