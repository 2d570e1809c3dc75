// Figures as SVG, drawn by gnuplot (DESIGN: gnuplot-nox, SVG terminal): panels of line series
// with labelled axes, legends, optional log axes and marked frequencies. Computing the data is
// the caller's business (python-control's response/plot split); this only draws.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace quadtune::report {

struct Series {
  std::string title;
  std::vector<double> x, y;
  std::string style = "lines";  // gnuplot style: lines, points, linespoints, impulses, boxes
  int width = 2;
};

struct Marker {  // a vertical line at x with a label
  double x = 0.0;
  std::string label;
};

struct Panel {
  std::string title, xlabel, ylabel;
  std::vector<Series> series;
  bool logx = false, logy = false;
  bool equal_axes = false;  // same scale on x and y (paths, Nyquist)
  std::vector<Marker> markers;
  std::vector<std::pair<double, double>> points;  // extra marked points (e.g. −1 + 0j)
  std::string points_title;
  double box_width = 0.0;  // bars: width in x units
  bool has_xrange = false, has_yrange = false;
  double xmin = 0, xmax = 0, ymin = 0, ymax = 0;
};

// Panels stacked vertically in one SVG of width x height pixels. Throws std::runtime_error if
// gnuplot fails.
std::string render_svg(const std::vector<Panel>& panels, int width, int height,
                       const std::string& title = "");

}  // namespace quadtune::report
