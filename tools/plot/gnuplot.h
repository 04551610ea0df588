#pragma once
// Figures drawn by gnuplot (Debian's gnuplot-nox), driven through a pipe:
// each figure's data written to files, one script, PNG (pngcairo) and SVG
// written beside each other. Files appear whole (renamed into place).
#include <string>
#include <utility>
#include <vector>

namespace magdot::plot {

struct Figure {
  Figure(std::string name_, std::string title_, std::string xlabel_, std::string ylabel_)
      : name(std::move(name_)), title(std::move(title_)), xlabel(std::move(xlabel_)), ylabel(std::move(ylabel_)) {}
  std::string name;   // the files are DIR/name.png and DIR/name.svg
  std::string title, xlabel, ylabel;
  // Data blocks (whitespace-separated columns, one row per line), referred
  // to by the plot commands as $data0, $data1, …
  std::vector<std::string> data;
  // gnuplot's `plot` clauses, e.g. "$data0 using 1:2 with lines title 'θ'".
  std::vector<std::string> plots;
  std::string extra;  // further `set` lines (ranges, styles)
};

// Draws each figure into `dir` as PNG and SVG; throws Error when gnuplot
// is missing or fails (its message in the error). Returns the files.
std::vector<std::string> draw(const std::vector<Figure>& figures, const std::string& dir);

}  // namespace magdot::plot
