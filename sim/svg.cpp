#include "sim/svg.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace plans::sim {

namespace {

constexpr double kWidth = 720, kHeight = 380;
constexpr double kLeft = 70, kRight = 20, kTop = 40, kBottom = 50;

// The smallest of 1, 2, 2.5, 5 × 10^k that is ≥ v.
double nice_ceiling(double v) {
  if (!(v > 0)) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (m * p >= v) return m * p;
  }
  return 10 * p;
}

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '&') out += "&amp;";
    else if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else out += c;
  }
  return out;
}

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

std::string to_svg(const Chart& chart) {
  double x_max = 0, y_top = chart.y_max > 0 ? nice_ceiling(chart.y_max) : 0.0;
  for (double x : chart.x_hours) x_max = std::max(x_max, x);
  if (y_top <= 0) {
    double m = 0;
    for (const auto& l : chart.lines) {
      for (double y : l.y) {
        if (std::isfinite(y)) m = std::max(m, y);
      }
    }
    y_top = nice_ceiling(1.05 * m);
  }
  x_max = std::max(x_max, 1e-9);
  const double pw = kWidth - kLeft - kRight, ph = kHeight - kTop - kBottom;
  auto px = [&](double x) { return kLeft + pw * x / x_max; };
  auto py = [&](double y) { return kTop + ph * (1 - std::min(y, y_top) / y_top); };

  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(1);
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kWidth << "\" height=\"" << kHeight
    << "\" viewBox=\"0 0 " << kWidth << ' ' << kHeight << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  s << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  s << "<text x=\"" << kWidth / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"14\">" << escape(chart.title)
    << "</text>\n";
  // Grid and ticks: x every 2 h (or 1/6 of the span), y in five steps.
  const double x_step = x_max >= 12 ? 2.0 : nice_ceiling(x_max / 6);
  for (double x = 0; x <= x_max + 1e-9; x += x_step) {
    s << "<line x1=\"" << px(x) << "\" y1=\"" << kTop << "\" x2=\"" << px(x) << "\" y2=\"" << kTop + ph
      << "\" stroke=\"#e0e0e0\"/>\n<text x=\"" << px(x) << "\" y=\"" << kTop + ph + 16
      << "\" text-anchor=\"middle\">" << number(x) << "</text>\n";
  }
  for (int i = 0; i <= 5; ++i) {
    const double y = y_top * i / 5;
    s << "<line x1=\"" << kLeft << "\" y1=\"" << py(y) << "\" x2=\"" << kLeft + pw << "\" y2=\"" << py(y)
      << "\" stroke=\"#e0e0e0\"/>\n<text x=\"" << kLeft - 6 << "\" y=\"" << py(y) + 4
      << "\" text-anchor=\"end\">" << number(y) << "</text>\n";
  }
  s << "<rect x=\"" << kLeft << "\" y=\"" << kTop << "\" width=\"" << pw << "\" height=\"" << ph
    << "\" fill=\"none\" stroke=\"black\"/>\n";
  s << "<text x=\"" << kLeft + pw / 2 << "\" y=\"" << kHeight - 12 << "\" text-anchor=\"middle\">time, h</text>\n";
  s << "<text transform=\"translate(18," << kTop + ph / 2 << ") rotate(-90)\" text-anchor=\"middle\">"
    << escape(chart.y_label) << "</text>\n";
  // Lines, then the legend.
  for (const auto& l : chart.lines) {
    s << "<polyline fill=\"none\" stroke=\"" << l.colour << "\" stroke-width=\"1.5\""
      << (l.dashed ? " stroke-dasharray=\"6 4\"" : "") << " points=\"";
    const std::size_t n = std::min(l.y.size(), chart.x_hours.size());
    for (std::size_t i = 0; i < n; ++i) {
      if (std::isfinite(l.y[i])) s << px(chart.x_hours[i]) << ',' << py(l.y[i]) << ' ';
    }
    s << "\"/>\n";
  }
  double ly = kTop + 14;
  s << "<rect x=\"" << kLeft + 4 << "\" y=\"" << kTop + 2 << "\" width=\"290\" height=\""
    << 16 * chart.lines.size() + 4 << "\" fill=\"white\" fill-opacity=\"0.85\"/>\n";
  for (const auto& l : chart.lines) {
    s << "<line x1=\"" << kLeft + 10 << "\" y1=\"" << ly - 4 << "\" x2=\"" << kLeft + 40 << "\" y2=\"" << ly - 4
      << "\" stroke=\"" << l.colour << "\" stroke-width=\"2\"" << (l.dashed ? " stroke-dasharray=\"6 4\"" : "")
      << "/>\n<text x=\"" << kLeft + 46 << "\" y=\"" << ly << "\">" << escape(l.label) << "</text>\n";
    ly += 16;
  }
  s << "</svg>\n";
  return s.str();
}

}  // namespace plans::sim
