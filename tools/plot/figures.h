#pragma once
// The accuracy figures of `magdot plot` (docs/accuracy.md): per joint, the
// angle against the truth over time with its σ band and the flagged frames
// (as the MagDot paper's Fig. 8), the error against the angle (Fig. 9), the
// error's histogram, the error in windows over the session (its drift
// figure), and the Cramér-Rao bound along the session beside the error
// reached.
#include <functional>
#include <string>
#include <vector>

namespace magdot::plot {

struct PlotOptions {
  std::string angles;      // joint angles CSV (magdot replay, magdot echo magdot/joint_angles)
  std::string truth;       // the truth (simulate's truth.csv), or empty
  std::string crlb;        // the bound per frame (magdot crlb --out), or empty
  std::string out_dir;
  std::string joint;       // one joint, or empty: every joint of the angles
  double window_s = 0.0;   // the error windows (0: a twentieth of the session, at least 1 s)
};

// Writes the figures as PNG and SVG into o.out_dir and returns the files.
// Throws Error naming file, line and column of bad input, a joint the
// angles do not hold, or a gnuplot that is missing or fails.
std::vector<std::string> plot_accuracy(const PlotOptions& o, const std::function<void(double)>& progress);

}  // namespace magdot::plot
