#include "svg_plot.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>

#include "quadtune/io/files.hpp"
#include "quadtune/io/input_error.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

extern char** environ;

namespace quadtune::report {
namespace {

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

namespace {

// What gnuplot can draw of a panel: the points that are finite (and positive on a log axis);
// a series with none left out (a diverged run's NaN, a failure's null statistics). A panel with
// nothing left says so in place of its plot.
Panel drawable(const Panel& p) {
  auto ok = [&](double x, double y) {
    return std::isfinite(x) && std::isfinite(y) && (!p.logx || x > 0.0) && (!p.logy || y > 0.0);
  };
  Panel out = p;
  out.series.clear();
  for (const Series& s : p.series) {
    Series kept = s;
    kept.x.clear();
    kept.y.clear();
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
      if (ok(s.x[i], s.y[i])) {
        kept.x.push_back(s.x[i]);
        kept.y.push_back(s.y[i]);
      }
    if (!kept.x.empty()) out.series.push_back(std::move(kept));
  }
  out.points.clear();
  for (const auto& [x, y] : p.points)
    if (ok(x, y)) out.points.emplace_back(x, y);
  return out;
}

}  // namespace

std::string render_svg(const std::vector<Panel>& given, int width, int height,
                       const std::string& title) {
  std::vector<Panel> panels;
  for (const Panel& p : given) panels.push_back(drawable(p));
  std::ostringstream g;
  g.precision(10);
  g << "set terminal svg size " << width << "," << height
    << " dynamic enhanced font 'Helvetica,13' background rgb 'white'\n";
  g << "set encoding utf8\nset grid lc rgb '#dddddd'\nset key outside right top box opaque\n";
  g << "set border lw 1.2\nset tics nomirror\nset style fill solid 0.7\n";
  // Data blocks first, one per series.
  int block = 0;
  for (const Panel& p : panels) {
    for (const Series& s : p.series) {
      g << "$d" << block++ << " << EOD\n";
      // At most ~1500 points a series: finer than the figure's pixels, and small files.
      const size_t stride = std::max<size_t>(1, (s.x.size() + 1499) / 1500);
      for (size_t i = 0; i < s.x.size(); ++i)
        if ((i % stride == 0 || i + 1 == s.x.size()) && std::isfinite(s.x[i]) &&
            std::isfinite(s.y[i]))
          g << s.x[i] << " " << s.y[i] << "\n";
      g << "EOD\n";
    }
    if (!p.points.empty()) {
      g << "$d" << block++ << " << EOD\n";
      for (const auto& [x, y] : p.points) g << x << " " << y << "\n";
      g << "EOD\n";
    }
  }
  g << "set multiplot layout " << panels.size() << ",1";
  if (!title.empty()) g << " title " << quoted(title) << " font 'Helvetica,15'";
  g << "\n";
  block = 0;
  for (const Panel& p : panels) {
    g << "unset logscale\nunset arrow\nunset label\nset size noratio\n";
    g << "set title " << quoted(p.title) << "\n";
    g << "set xlabel " << quoted(p.xlabel) << "\nset ylabel " << quoted(p.ylabel) << "\n";
    if (p.logx)
      g << "set logscale x\nset format x '10^{%L}'\n";
    else
      g << "set format x '% g'\n";
    if (p.logy) g << "set logscale y\n";
    if (p.equal_axes) g << "set size ratio -1\n";
    g << "set xrange [*:*]\nset yrange [*:*]\n";
    if (p.has_xrange) g << "set xrange [" << p.xmin << ":" << p.xmax << "]\n";
    if (p.has_yrange) g << "set yrange [" << p.ymin << ":" << p.ymax << "]\n";
    for (const Marker& m : p.markers) {
      g << "set arrow from " << m.x << ", graph 0 to " << m.x
        << ", graph 1 nohead dt 2 lw 1.5 lc rgb '#aa3333'\n";
      g << "set label " << quoted(m.label) << " at " << m.x
        << ", graph 0.95 left offset 0.5,0 tc rgb '#aa3333' font 'Helvetica,11'\n";
    }
    if (p.box_width > 0.0) g << "set boxwidth " << p.box_width << " absolute\n";
    if (p.series.empty() && p.points.empty()) {
      // Nothing finite to draw: an empty frame that says so (gnuplot refuses an empty plot).
      g << "unset logscale\nset xrange [0:1]\nset yrange [0:1]\n"
        << "set label 'no finite values to plot' at graph 0.5, graph 0.5 center\n"
        << "plot 2 notitle\n";
      continue;
    }
    g << "plot ";
    bool first = true;
    for (const Series& s : p.series) {
      if (!first) g << ", ";
      first = false;
      g << "$d" << block++ << " using 1:2 with " << s.style << " lw " << s.width << " title "
        << quoted(s.title);
    }
    if (!p.points.empty()) {
      if (!first) g << ", ";
      g << "$d" << block++ << " using 1:2 with points pt 7 ps 1.2 lc rgb '#cc0000' title "
        << quoted(p.points_title);
    }
    g << "\n";
  }
  g << "unset multiplot\n";
  // gnuplot reads the script from a file and writes the SVG on stdout. It runs by posix_spawn,
  // not std::system, which would ignore SIGINT in this process while gnuplot runs; the
  // temporaries are tracked so that a signal removes them (io/files.hpp).
  const auto dir = std::filesystem::temp_directory_path();
  static int figure = 0;
  const std::string stem =
      (dir / ("quadtune-plot-" + std::to_string(::getpid()) + "-" + std::to_string(figure++)))
          .string();
  const std::string script = stem + ".gp", out = stem + ".svg", err_file = stem + ".err";
  const int slots[3] = {track_temporary(script), track_temporary(out), track_temporary(err_file)};
  std::ofstream(script) << g.str();
  posix_spawn_file_actions_t io;
  posix_spawn_file_actions_init(&io);
  posix_spawn_file_actions_addopen(&io, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_addopen(&io, 2, err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  std::string arg0 = "gnuplot", arg1 = script;
  char* argv[] = {arg0.data(), arg1.data(), nullptr};
  pid_t child = 0;
  int status = -1;
  const int spawned = posix_spawnp(&child, "gnuplot", &io, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&io);
  if (spawned == 0)
    while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
    }
  std::ifstream in(out);
  std::stringstream svg;
  svg << in.rdbuf();
  std::ifstream err_in(err_file);
  std::stringstream err;
  err << err_in.rdbuf();
  for (const std::string& f : {script, out, err_file}) std::filesystem::remove(f);
  for (int slot : slots) untrack_temporary(slot);
  if (spawned != 0) throw std::runtime_error("cannot run gnuplot (is gnuplot-nox installed?)");
  const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!ok || svg.str().find("</svg>") == std::string::npos)
    // gnuplot refuses data it cannot draw (e.g. a log axis over zero costs): the input's fault.
    throw InputError("a figure could not be drawn (gnuplot: " + err.str().substr(0, 200) + ")");
  return svg.str();
}

}  // namespace quadtune::report
