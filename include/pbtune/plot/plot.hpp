// Figures as plain structs, drawn by PLplot (Debian: libplplot-dev; the output drivers are
// loaded by PLplot at run time: `svg` from libplplot17, `pngcairo` from plplot-driver-cairo).
// Nothing of PLplot shows in this header, and pbtune_plot does not link it: the drawing is the
// module pbtune_plot_plplot.so, loaded with dlopen on the first plot ($PBTUNE_PLOT_MODULE, else
// next to the executable, else <prefix>/<libdir>/pbtune). The file format follows the extension:
// .png (pngcairo) or .svg (svg). Output is deterministic (the same figure gives the same bytes) and
// needs no display. White page, black axes, light grey grid, a fixed ten-colour palette.
//
// Every axis label should carry its unit ("t [s]"); PLplot's escapes work in labels ("#gw" is
// omega). A log axis takes positive data only: points <= 0 are left out of a series.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace pbtune::plot {

enum class LineStyle { kSolid, kDashed, kDotted };
enum class LegendPosition { kTopRight, kBottomRight, kTopLeft, kBottomLeft, kNone };

constexpr int kAuto = -1;  // the next palette colour of the axes

struct Series {
  Series() = default;
  Series(std::string label_, std::vector<double> x_, std::vector<double> y_, int colour_ = kAuto,
         LineStyle style_ = LineStyle::kSolid, double width_ = 2.0)
      : label(std::move(label_)), x(std::move(x_)), y(std::move(y_)), colour(colour_),
        style(style_), width(width_) {}
  std::string label;  // legend text; empty: not in the legend
  std::vector<double> x, y;
  int colour{kAuto};  // palette index 0..9
  LineStyle style{LineStyle::kSolid};
  double width{2.0};  // line width (PLplot units)
};

// A horizontal (y = value) or vertical (x = value) line across the axes: limits, targets.
struct RefLine {
  RefLine() = default;
  RefLine(std::string label_, double value_, bool vertical_ = false, int colour_ = kAuto,
          LineStyle style_ = LineStyle::kDashed)
      : label(std::move(label_)), value(value_), vertical(vertical_), colour(colour_),
        style(style_) {}
  std::string label;
  double value{0.0};
  bool vertical{false};
  int colour{kAuto};
  LineStyle style{LineStyle::kDashed};
};

// A filled band between lo and hi over x (a confidence band).
struct Band {
  Band() = default;
  Band(std::string label_, std::vector<double> x_, std::vector<double> lo_, std::vector<double> hi_,
       int colour_ = kAuto)
      : label(std::move(label_)), x(std::move(x_)), lo(std::move(lo_)), hi(std::move(hi_)),
        colour(colour_) {}
  std::string label;
  std::vector<double> x, lo, hi;
  int colour{kAuto};
};

// A point with a symbol and a text beside it (a crossover with its margin).
struct Marker {
  Marker() = default;
  Marker(std::string text_, double x_, double y_, int colour_ = kAuto)
      : text(std::move(text_)), x(x_), y(y_), colour(colour_) {}
  std::string text;
  double x{0.0}, y{0.0};
  int colour{kAuto};
};

struct Axes {
  Axes() = default;
  Axes(std::string title_, std::string x_label_, std::string y_label_, bool log_x_ = false,
       bool log_y_ = false)
      : title(std::move(title_)), x_label(std::move(x_label_)), y_label(std::move(y_label_)),
        log_x(log_x_), log_y(log_y_) {}
  std::string title, x_label, y_label;
  bool log_x{false}, log_y{false};
  // Limits; min >= max means automatic (the data's range, 5 % padding).
  double x_min{0.0}, x_max{0.0}, y_min{0.0}, y_max{0.0};
  LegendPosition legend{LegendPosition::kTopRight};
  std::vector<Band> bands;
  std::vector<Series> series;
  std::vector<RefLine> lines;
  std::vector<Marker> markers;
};

struct Figure {
  std::string title;             // above the first row; empty: none
  int rows{1}, cols{1};          // subplot grid, filled row by row from axes[0]
  int width{1200}, height{800};  // pixels (PNG) or points (SVG)
  // One legend for the whole figure, in a strip under the title (each label once, in order of
  // first appearance), instead of one per axes: the axes keep their data uncovered.
  bool shared_legend{false};
  std::vector<Axes> axes;
};

// The palette colour i (0..9) as "#rrggbb" (the stroke colour the SVG shows).
std::string PaletteColour(int index);

// The PLplot device for a path (".png" -> "pngcairo", ".svg" -> "svg"). Throws InputError
// "<option>: <path>: ..." for another extension.
std::string DeviceFor(const std::string& option, const std::string& path);

// Throws InputError "<option>: plotting needs pbtune's plot module <path>, which does not load
// (<why>); it needs PLplot: Debian packages ..." unless the plot module loads, and "<option>:
// plotting to <path> needs PLplot's <device> driver, which is not installed in <folder> (Debian
// package <package>)" unless the driver's description and shared object are present in PLplot's
// driver folder (PLPLOT_DRV_DIR, else the folder PLplot was built with) and the object loads.
// Call before any work: PLplot itself ends the process when a driver is missing.
void CheckPlotDevice(const std::string& option, const std::string& path);

// Draws the figure to path (through a temporary file renamed into place) with the plot module.
// Throws InputError for an empty figure, axes with mismatched series sizes, a bad extension, or a
// module that does not load.
void WritePlot(const Figure& figure, const std::string& path);

// The figure as an SVG element for inline use in HTML: the svg driver's output (through a
// temporary file in the system's temporary folder) without its XML declaration, DOCTYPE and
// namespace attributes (an inline <svg> needs none, and they name http: URLs). Throws InputError
// when the temporary file cannot be written or the svg driver is missing.
std::string RenderSvgElement(const Figure& figure);

}  // namespace pbtune::plot
