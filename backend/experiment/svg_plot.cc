// Bar charts as SVG: grouped bars, y ticks, legend.
#include "experiment/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace tandem::experiment {
namespace {

std::string Escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

const char* Color(size_t series) {
  static const char* const kColors[] = {"#3b6fb6", "#c8863c", "#5a9e5a", "#9a5ab0", "#b04a4a"};
  return kColors[series % 5];
}

}  // namespace

std::string BarChartSvg(const BarChart& c) {
  double y_max = c.y_max;
  if (y_max <= 0) {
    y_max = 1;
    for (const auto& g : c.groups) {
      for (const double v : g.values) y_max = std::max(y_max, v);
    }
  }
  const size_t n_series = std::max<size_t>(1, c.series.size());
  const double left = 60, top = 40, plot_h = 220, group_w = 18.0 * n_series + 14;
  const double width = std::max({left + 20 + group_w * static_cast<double>(c.groups.size()),
                                 left + 130.0 * static_cast<double>(c.series.size()) + 20,
                                 left + 8.0 * static_cast<double>(c.title.size()) + 20, 360.0});
  const double height = top + plot_h + 90;
  std::ostringstream os;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
                "font-family=\"sans-serif\" font-size=\"11\">\n",
                width, height);
  os << buf << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  os << "<text x=\"" << left << "\" y=\"20\" font-size=\"14\">" << Escape(c.title) << "</text>\n";
  for (int k = 0; k <= 4; ++k) {
    const double v = y_max * k / 4, y = top + plot_h - plot_h * k / 4;
    std::snprintf(buf, sizeof buf,
                  "<line x1=\"%.0f\" y1=\"%.1f\" x2=\"%.0f\" y2=\"%.1f\" stroke=\"#ddd\"/>"
                  "<text x=\"%.0f\" y=\"%.1f\" text-anchor=\"end\">%g</text>\n",
                  left, y, width - 10, y, left - 4, y + 4, std::round(v * 100) / 100);
    os << buf;
  }
  std::snprintf(buf, sizeof buf,
                "<text transform=\"translate(14,%.0f) rotate(-90)\" text-anchor=\"middle\">%s"
                "</text>\n",
                top + plot_h / 2, Escape(c.y_label).c_str());
  os << buf;
  for (size_t g = 0; g < c.groups.size(); ++g) {
    const double x0 = left + 10 + group_w * static_cast<double>(g);
    for (size_t s = 0; s < c.groups[g].values.size(); ++s) {
      const double v = c.groups[g].values[s];
      if (v < 0) continue;
      const double h = plot_h * std::min(v, y_max) / y_max;
      std::snprintf(buf, sizeof buf,
                    "<rect x=\"%.1f\" y=\"%.1f\" width=\"16\" height=\"%.1f\" fill=\"%s\">"
                    "<title>%s: %g</title></rect>\n",
                    x0 + 18.0 * static_cast<double>(s), top + plot_h - h, h, Color(s),
                    Escape(s < c.series.size() ? c.series[s] : "").c_str(), v);
      os << buf;
    }
    std::snprintf(buf, sizeof buf,
                  "<text transform=\"translate(%.1f,%.0f) rotate(45)\">%s</text>\n", x0 + 4,
                  top + plot_h + 12, Escape(c.groups[g].label).c_str());
    os << buf;
  }
  for (size_t s = 0; s < c.series.size(); ++s) {
    const double x = left + 130.0 * static_cast<double>(s);
    std::snprintf(buf, sizeof buf,
                  "<rect x=\"%.0f\" y=\"%.0f\" width=\"10\" height=\"10\" fill=\"%s\"/>"
                  "<text x=\"%.0f\" y=\"%.0f\">%s</text>\n",
                  x, height - 16, Color(s), x + 14, height - 7, Escape(c.series[s]).c_str());
    os << buf;
  }
  os << "</svg>\n";
  return os.str();
}

}  // namespace tandem::experiment
