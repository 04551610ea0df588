#include "plot/gnuplot.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/error.h"

namespace magdot::plot {
namespace {

namespace fs = std::filesystem;

constexpr int kWidth = 1000, kHeight = 500;

// A gnuplot string literal: single quotes, a quote doubled.
std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

std::string script_of(const Figure& f, const std::string& terminal, const std::string& out) {
  std::ostringstream s;
  s << "set terminal " << terminal << "\nset output " << quoted(out) << "\n";
  for (size_t i = 0; i < f.data.size(); ++i) s << "$data" << i << " << EOD\n" << f.data[i] << "EOD\n";
  s << "set title " << quoted(f.title) << " noenhanced\nset xlabel " << quoted(f.xlabel) << " noenhanced\nset ylabel "
    << quoted(f.ylabel) << " noenhanced\nset grid\nset key outside right top noenhanced\n"
    << f.extra << "\nplot ";
  for (size_t i = 0; i < f.plots.size(); ++i) s << (i ? ", \\\n     " : "") << f.plots[i];
  s << "\nunset output\nreset\n";
  return s.str();
}

}  // namespace

std::vector<std::string> draw(const std::vector<Figure>& figures, const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) fail(dir, 0, "--out", "cannot create the directory: " + ec.message());
  std::string script;
  std::vector<std::pair<std::string, std::string>> renames;  // temporary -> final
  for (const Figure& f : figures) {
    for (const auto& [ext, terminal] : {std::pair<std::string, std::string>{"png", "pngcairo size " + std::to_string(kWidth) + "," +
                                                                                        std::to_string(kHeight) + " font 'Sans,10'"},
                                        {"svg", "svg size " + std::to_string(kWidth) + "," + std::to_string(kHeight) +
                                                    " font 'Sans,10'"}}) {
      const std::string final_path = dir + "/" + f.name + "." + ext;
      const std::string temp = dir + "/." + f.name + "." + ext + ".tmp";
      script += script_of(f, terminal, temp);
      renames.emplace_back(temp, final_path);
    }
  }
  const std::string script_path = dir + "/.plot.gp.tmp", log_path = dir + "/.plot.log.tmp";
  {
    std::ofstream s(script_path);
    s << script;
    if (!s) fail(script_path, 0, "--out", "cannot write the gnuplot script");
  }
  const pid_t pid = ::fork();
  if (pid < 0) fail("", 0, "gnuplot", "cannot start a process");
  if (pid == 0) {
    std::freopen(log_path.c_str(), "w", stderr);
    std::freopen("/dev/null", "w", stdout);
    ::execlp("gnuplot", "gnuplot", script_path.c_str(), static_cast<char*>(nullptr));
    std::fprintf(stderr, "cannot run gnuplot (Debian's gnuplot-nox): %s\n", std::strerror(errno));
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  std::ifstream log(log_path);
  std::string first;
  std::getline(log, first);
  for (std::string line; first.empty() && std::getline(log, line);) first = line;
  fs::remove(script_path, ec);
  fs::remove(log_path, ec);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    for (const auto& [t, f] : renames) fs::remove(t, ec);
    fail("", 0, "gnuplot", first.empty() ? "failed" : first);
  }
  std::vector<std::string> files;
  for (const auto& [t, f] : renames) {
    fs::rename(t, f, ec);
    if (ec) fail(f, 0, "--out", "cannot write: " + ec.message());
    files.push_back(f);
  }
  return files;
}

}  // namespace magdot::plot
