// A small SVG line chart: time on x (hours), one or more series on y, axes with ticks, a legend.
// Enough for the report-style figures in docs/accuracy/; no dependencies.
#pragma once

#include <string>
#include <vector>

namespace plans::sim {

struct Line {
  std::string label;
  std::string colour;   // any SVG colour
  bool dashed = false;
  std::vector<double> y;  // one value per x; NaN leaves a gap
};

struct Chart {
  std::string title;
  std::string y_label;
  std::vector<double> x_hours;
  std::vector<Line> lines;
  // Upper limit of the y axis, rounded up to a "nice" number; ≤ 0: from the largest value.
  double y_max = 0;
};

// The chart as a complete SVG document.
std::string to_svg(const Chart& chart);

}  // namespace plans::sim
