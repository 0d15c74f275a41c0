// The plot module (pbtune_plot_plplot.so): the figures drawn with PLplot. The CLI loads it at run
// time (plot_module.hpp) only when a command draws, so that pbtune runs without PLplot installed.
#include <plstream.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>

#include "palette.hpp"
#include "pbtune/error.hpp"
#include "plot_module.hpp"

namespace pbtune::plot {

namespace {

// cmap0 slots: 0 page, 1 axes and text, 2 grid, 3..12 palette, 13..22 palette at 25 % (bands).
constexpr int kPage = 0, kInk = 1, kGrid = 2, kFirst = 3, kFirstBand = 13;
// Character scale of the figure being drawn: PLplot's characters grow with the page, so the
// scale is 0.62 at 1400 pixels (the larger side) and in proportion to 1/size elsewhere, which
// keeps text the same size in pixels. Set by WritePlot; one figure per thread at a time.
thread_local double kText = 0.62;

struct Range {
  double lo{std::numeric_limits<double>::infinity()}, hi{-std::numeric_limits<double>::infinity()};
  void Add(double v) {
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  bool Valid() const { return lo <= hi; }
};

double Tx(double v, bool log) { return log ? (v > 0.0 ? std::log10(v) : std::nan("")) : v; }

PLINT Style(LineStyle s) { return s == LineStyle::kSolid ? 1 : s == LineStyle::kDashed ? 2 : 3; }

// A window [lo, hi] from the data (5 % padding; a decade rounded out on a log axis) unless given.
void Window(double given_lo, double given_hi, Range data, bool log, double& lo, double& hi) {
  if (given_lo < given_hi) {
    lo = Tx(given_lo, log), hi = Tx(given_hi, log);
    return;
  }
  if (!data.Valid()) data.lo = 0.0, data.hi = 1.0;
  if (log) {
    lo = std::floor(data.lo), hi = std::ceil(data.hi);
    if (hi <= lo) hi = lo + 1.0;
    return;
  }
  double span = data.hi - data.lo;
  if (span <= 0.0) span = std::max(std::abs(data.hi), 1.0);
  lo = data.lo - 0.05 * span, hi = data.hi + 0.05 * span;
}

// Legend entries: a line (series, reference lines) or a colour box (bands).
struct Legend {
  std::vector<PLINT> opt, line_colour, line_style, box_colour;
  std::vector<PLFLT> line_width;
  std::vector<std::string> text;
};

void DrawLegend(plstream& pls, Legend l, PLINT position, PLINT rows, PLINT options) {
  const std::size_t n = l.text.size();
  std::vector<const char*> t, sy(n, "#(728)");
  for (const auto& s : l.text) t.push_back(s.c_str());
  std::vector<PLINT> text_colour(n, kInk), box_pattern(n, 0), symbol_colour(n, kInk),
      symbol_number(n, 1);
  std::vector<PLFLT> box_scale(n, 0.8), box_line_width(n, 1.0), symbol_scale(n, 1.0);
  const PLINT columns =
      static_cast<PLINT>((n + static_cast<std::size_t>(rows) - 1) / static_cast<std::size_t>(rows));
  PLFLT w = 0.0, h = 0.0;
  pls.col0(kInk);
  pls.legend(&w, &h, options, position, 0.01, 0.02, 0.05, kPage, kInk, 1, rows, columns,
             static_cast<PLINT>(n), l.opt.data(), 0.7, 0.9, 1.8, 0.0, text_colour.data(), t.data(),
             l.box_colour.data(), box_pattern.data(), box_scale.data(), box_line_width.data(),
             l.line_colour.data(), l.line_style.data(), l.line_width.data(), symbol_colour.data(),
             symbol_scale.data(), symbol_number.data(), sy.data());
}

// The shared legend: one row of entries centred in the strip [y0, y1] of the page. Text widths
// are estimated from the character height (0.7 of it per character); a row too long for the
// page is drawn with smaller text.
void DrawStrip(plstream& pls, const Legend& l, double y0, double y1) {
  pls.vpor(0.0, 1.0, y0, y1);
  pls.wind(0.0, 1.0, 0.0, 1.0);
  PLFLT xmin, xmax, ymin, ymax, def, height;
  pls.gspa(xmin, xmax, ymin, ymax);    // mm
  pls.gchr(def, height);               // mm
  double em = height / (xmax - xmin);  // a character height as a fraction of the width
  auto layout = [&](std::vector<double>& width) {
    width.clear();
    double total = 0.0;
    for (const auto& t : l.text) {
      width.push_back(3.0 * em + 1.5 * em + 0.7 * em * static_cast<double>(t.size()));
      total += width.back() + (width.size() > 1 ? 2.0 * em : 0.0);
    }
    return total;
  };
  std::vector<double> width;
  double total = layout(width);
  if (total > 0.96) {  // too long for one row: smaller text
    pls.schr(0.0, kText * 0.96 / total);
    pls.gchr(def, height);
    em = height / (xmax - xmin);
    total = layout(width);
  }
  const double sample = 3.0 * em, gap = 1.5 * em, space = 2.0 * em;
  double x = std::max(0.01, 0.5 - total / 2.0);
  for (std::size_t k = 0; k < l.text.size(); ++k) {
    if (l.opt[k] == PL_LEGEND_COLOR_BOX) {
      pls.col0(l.box_colour[k]);
      PLFLT bx[4] = {x, x + sample, x + sample, x}, by[4] = {0.3, 0.3, 0.7, 0.7};
      pls.fill(4, bx, by);
    } else {
      pls.col0(l.line_colour[k]);
      pls.lsty(l.line_style[k]);
      pls.width(l.line_width[k]);
      PLFLT lx[2] = {x, x + sample}, ly[2] = {0.5, 0.5};
      pls.line(2, lx, ly);
      pls.lsty(1);
      pls.width(1.0);
    }
    pls.col0(kInk);
    pls.ptex(x + sample + gap, 0.5, 1.0, 0.0, 0.0, l.text[k].c_str());
    x += width[k] + space;
  }
  pls.schr(0.0, kText);
}

// Colours: each element with kAuto takes the next palette colour, in drawing order.
struct Palette {
  int next{0};
  int operator()(int c) { return c == kAuto ? (next++) % 10 : ((c % 10) + 10) % 10; }
};

// The axes' window in plot coordinates (log10 on a log axis): given, or from the data.
struct PlotWindow {
  double x0, x1, y0, y1;
};

PlotWindow WindowOf(const Axes& ax) {
  Range xr, yr;
  for (const Series& s : ax.series) {
    if (s.x.size() != s.y.size()) {
      throw InputError("plot: series '" + s.label + "' has " + std::to_string(s.x.size()) +
                       " x and " + std::to_string(s.y.size()) + " y values");
    }
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      const double x = Tx(s.x[k], ax.log_x), y = Tx(s.y[k], ax.log_y);
      if (std::isfinite(x) && std::isfinite(y)) xr.Add(x), yr.Add(y);
    }
  }
  for (const Band& b : ax.bands) {
    if (b.x.size() != b.lo.size() || b.x.size() != b.hi.size()) {
      throw InputError("plot: band '" + b.label + "' has x, lo and hi of different sizes");
    }
    for (std::size_t k = 0; k < b.x.size(); ++k) {
      xr.Add(Tx(b.x[k], ax.log_x)), yr.Add(Tx(b.lo[k], ax.log_y)), yr.Add(Tx(b.hi[k], ax.log_y));
    }
  }
  for (const RefLine& l : ax.lines)
    (l.vertical ? xr : yr).Add(Tx(l.value, l.vertical ? ax.log_x : ax.log_y));
  for (const Marker& m : ax.markers) xr.Add(Tx(m.x, ax.log_x)), yr.Add(Tx(m.y, ax.log_y));
  PlotWindow w{};
  Window(ax.x_min, ax.x_max, xr, ax.log_x, w.x0, w.x1);
  Window(ax.y_min, ax.y_max, yr, ax.log_y, w.y0, w.y1);
  return w;
}

// Frame, grid, ticks and labels.
void DrawFrame(plstream& pls, const Axes& ax, const PlotWindow& w) {
  pls.wind(w.x0, w.x1, w.y0, w.y1);
  pls.width(1.0);
  pls.lsty(1);
  const std::string xo = std::string(ax.log_x ? "l" : ""), yo = std::string(ax.log_y ? "l" : "");
  pls.col0(kGrid);
  pls.box(("g" + xo).c_str(), 0.0, 0, ("g" + yo).c_str(), 0.0, 0);
  pls.col0(kInk);
  pls.box(("bcnst" + xo).c_str(), 0.0, 0, ("bcnstv" + yo).c_str(), 0.0, 0);
  pls.lab(ax.x_label.c_str(), ax.y_label.c_str(), ax.title.c_str());
}

// A legend entry, in drawing order (none for an empty label).
void AddEntry(Legend& legend, const std::string& label, PLINT kind, int c, LineStyle st, double w) {
  if (label.empty()) return;
  legend.opt.push_back(kind), legend.text.push_back(label);
  legend.line_colour.push_back(kFirst + c), legend.line_style.push_back(Style(st));
  legend.line_width.push_back(w);
  legend.box_colour.push_back(kFirstBand + c);
}

// Bands: filled between lo and hi (not drawn when a point is not finite).
void DrawBands(plstream& pls, const Axes& ax, Palette& colour, Legend& legend) {
  for (const Band& b : ax.bands) {
    const int c = colour(b.colour);
    std::vector<PLFLT> px, py;
    for (std::size_t k = 0; k < b.x.size(); ++k)
      px.push_back(Tx(b.x[k], ax.log_x)), py.push_back(Tx(b.hi[k], ax.log_y));
    for (std::size_t k = b.x.size(); k-- > 0;)
      px.push_back(Tx(b.x[k], ax.log_x)), py.push_back(Tx(b.lo[k], ax.log_y));
    bool finite = px.size() >= 3;
    for (std::size_t k = 0; k < px.size() && finite; ++k)
      finite = std::isfinite(px[k]) && std::isfinite(py[k]);
    if (finite) {
      pls.col0(kFirstBand + c);
      pls.fill(static_cast<PLINT>(px.size()), px.data(), py.data());
    }
    AddEntry(legend, b.label, PL_LEGEND_COLOR_BOX, c, LineStyle::kSolid, 1.0);
  }
}

// Series: runs of finite points, drawn one polyline each.
void DrawSeries(plstream& pls, const Axes& ax, Palette& colour, Legend& legend) {
  for (const Series& s : ax.series) {
    const int c = colour(s.colour);
    pls.col0(kFirst + c);
    pls.lsty(Style(s.style));
    pls.width(s.width);
    std::vector<PLFLT> px, py;
    auto flush = [&] {
      if (px.size() >= 2) pls.line(static_cast<PLINT>(px.size()), px.data(), py.data());
      px.clear(), py.clear();
    };
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      const double x = Tx(s.x[k], ax.log_x), y = Tx(s.y[k], ax.log_y);
      if (std::isfinite(x) && std::isfinite(y)) {
        px.push_back(x), py.push_back(y);
      } else {
        flush();
      }
    }
    flush();
    AddEntry(legend, s.label, PL_LEGEND_LINE, c, s.style, s.width);
  }
}

// Reference lines across the whole window.
void DrawRefLines(plstream& pls, const Axes& ax, const PlotWindow& w, Palette& colour,
                  Legend& legend) {
  for (const RefLine& l : ax.lines) {
    const int c = colour(l.colour);
    const double v = Tx(l.value, l.vertical ? ax.log_x : ax.log_y);
    if (std::isfinite(v)) {
      pls.col0(kFirst + c);
      pls.lsty(Style(l.style));
      pls.width(1.5);
      PLFLT px[2] = {l.vertical ? v : w.x0, l.vertical ? v : w.x1},
            py[2] = {l.vertical ? w.y0 : v, l.vertical ? w.y1 : v};
      pls.line(2, px, py);
    }
    AddEntry(legend, l.label, PL_LEGEND_LINE, c, l.style, 1.5);
  }
  pls.lsty(1);
  pls.width(1.0);
}

// Markers with their texts: beside the marker, moved up (else down) in steps of a line until the
// text's box overlaps no text placed before it, so that neighbouring margins stay readable. The
// viewport (vx0..vy1, page-normalised) sizes a character in world units.
void DrawMarkers(plstream& pls, const Axes& ax, const PlotWindow& w, double vx0, double vx1,
                 double vy0, double vy1, Palette& colour) {
  const double x0 = w.x0, x1 = w.x1, y0 = w.y0, y1 = w.y1;
  PLFLT sx0, sx1, sy0, sy1, def, char_mm;
  pls.gspa(sx0, sx1, sy0, sy1);  // the page in mm
  pls.schr(0.0, 0.85 * kText);
  pls.gchr(def, char_mm);
  const double char_h = char_mm / ((vy1 - vy0) * (sy1 - sy0)) * (y1 - y0);  // world units
  const double char_w = char_mm / ((vx1 - vx0) * (sx1 - sx0)) * (x1 - x0);
  struct Box {
    double x0, x1, y0, y1;
  };
  std::vector<Box> placed;
  for (const Marker& m : ax.markers) {
    const int c = colour(m.colour);
    PLFLT px = Tx(m.x, ax.log_x), py = Tx(m.y, ax.log_y);
    if (!std::isfinite(px) || !std::isfinite(py)) continue;
    pls.col0(kFirst + c);
    pls.schr(0.0, kText);
    pls.string(1, &px, &py, "#(728)");
    pls.col0(kInk);
    pls.schr(0.0, 0.85 * kText);
    const bool right_half = px > x0 + 0.65 * (x1 - x0);  // the text then ends at the marker
    const double tw = 0.62 * char_w * static_cast<double>(m.text.size()) + 0.5 * char_w;
    const double tx = px + (right_half ? -0.012 : 0.012) * (x1 - x0);
    const double bx0 = right_half ? tx - tw : tx, bx1 = right_half ? tx : tx + tw;
    auto free = [&](double yc) {
      if (yc + 0.75 * char_h > y1 || yc - 0.75 * char_h < y0) return false;
      for (const Box& b : placed) {
        if (bx0 < b.x1 && b.x0 < bx1 && yc - 0.75 * char_h < b.y1 && b.y0 < yc + 0.75 * char_h)
          return false;
      }
      return true;
    };
    double ty = py + 1.4 * char_h;
    for (int step = 0; step < 12 && !free(ty); ++step) ty += 1.6 * char_h;
    if (!free(ty)) {
      ty = py - 1.4 * char_h;
      for (int step = 0; step < 12 && !free(ty); ++step) ty -= 1.6 * char_h;
    }
    placed.push_back({bx0, bx1, ty - 0.75 * char_h, ty + 0.75 * char_h});
    pls.ptex(tx, ty, 1.0, 0.0, right_half ? 1.0 : 0.0, m.text.c_str());
  }
  pls.schr(0.0, kText);
}

// The axes' entries join the figure's shared legend (each label once).
void JoinLegend(const Legend& own, Legend& shared) {
  for (std::size_t k = 0; k < own.text.size(); ++k) {
    bool seen = false;
    for (const auto& e : shared.text) seen = seen || e == own.text[k];
    if (seen) continue;
    shared.opt.push_back(own.opt[k]), shared.text.push_back(own.text[k]),
        shared.line_colour.push_back(own.line_colour[k]);
    shared.line_style.push_back(own.line_style[k]), shared.line_width.push_back(own.line_width[k]);
    shared.box_colour.push_back(own.box_colour[k]);
  }
}

// The axes' own legend, in the corner the axes ask for.
void DrawAxesLegend(plstream& pls, const Axes& ax, const Legend& legend) {
  if (ax.legend == LegendPosition::kNone || legend.text.empty()) return;
  PLINT pos = PL_POSITION_INSIDE;
  pos |= ax.legend == LegendPosition::kTopRight || ax.legend == LegendPosition::kTopLeft
             ? PL_POSITION_TOP
             : PL_POSITION_BOTTOM;
  pos |= ax.legend == LegendPosition::kTopRight || ax.legend == LegendPosition::kBottomRight
             ? PL_POSITION_RIGHT
             : PL_POSITION_LEFT;
  DrawLegend(pls, legend, pos, static_cast<PLINT>(legend.text.size()),
             PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX);
}

void DrawAxes(plstream& pls, const Axes& ax, double vx0, double vx1, double vy0, double vy1,
              Legend* shared) {
  const PlotWindow w = WindowOf(ax);
  pls.vpor(vx0, vx1, vy0, vy1);
  DrawFrame(pls, ax, w);
  pls.wind(w.x0, w.x1, w.y0, w.y1);
  Palette colour;
  Legend legend;
  DrawBands(pls, ax, colour, legend);
  DrawSeries(pls, ax, colour, legend);
  DrawRefLines(pls, ax, w, colour, legend);
  DrawMarkers(pls, ax, w, vx0, vx1, vy0, vy1, colour);
  if (shared != nullptr) {
    JoinLegend(legend, *shared);
  } else {
    DrawAxesLegend(pls, ax, legend);
  }
}

}  // namespace

}  // namespace pbtune::plot

// The module's one entry point (plot_module.hpp): draws `figure` with PLplot's `device` to
// `file`. Returns 0, or 1 with the reason in *error (a bad figure, PLplot's failure); throws
// nothing across the module's boundary.
extern "C" __attribute__((visibility("default"))) int pbtune_plot_draw(
    const pbtune::plot::Figure* figure_ptr, const char* device, const char* file,
    std::string* error) {
  using namespace pbtune::plot;
  try {
    const Figure& figure = *figure_ptr;
    auto pls = std::make_unique<plstream>();
    pls->sdev(device);
    pls->sfnam(file);
    pls->spage(0.0, 0.0, figure.width, figure.height, 0, 0);
    pls->scmap0n(kFirstBand + 10);
    pls->scol0(kPage, 255, 255, 255);
    pls->scol0(kInk, 0, 0, 0);
    pls->scol0(kGrid, 215, 215, 215);
    for (int i = 0; i < 10; ++i) {
      pls->scol0(kFirst + i, kPalette[i][0], kPalette[i][1], kPalette[i][2]);
      pls->scol0a(kFirstBand + i, kPalette[i][0], kPalette[i][1], kPalette[i][2], 0.25);
    }
    pls->init();
    pls->adv(0);
    kText = 0.62 * 1400.0 / std::max(figure.width, figure.height);
    pls->schr(0.0, kText);
    // Page-normalised margins of each cell: room for tick labels, axis labels and the title.
    const double W = figure.width,
                 H = figure.height;  // margins in pixels, as fractions of the page
    // The title's band keeps a margin above the text; the page a margin below the last x label.
    const double title = figure.title.empty() ? 0.0 : 58.0 / H,
                 strip = figure.shared_legend ? 44.0 / H : 0.0, foot = 14.0 / H;
    const double top = title + strip;
    const double cw = 1.0 / figure.cols, ch = (1.0 - top - foot) / figure.rows;
    const double left = 112.0 / W, right = 22.0 / W, bottom = 72.0 / H, above = 42.0 / H;
    if (!figure.title.empty()) {
      pls->vpor(0.0, 1.0, 1.0 - title, 1.0);
      pls->wind(0.0, 1.0, 0.0, 1.0);
      pls->col0(kInk);
      pls->schr(0.0, 1.3 * kText);
      pls->ptex(0.5, 0.42, 1.0, 0.0, 0.5, figure.title.c_str());
      pls->schr(0.0, kText);
    }
    Legend shared;
    for (std::size_t k = 0; k < figure.axes.size(); ++k) {
      const int r = static_cast<int>(k) / figure.cols, c = static_cast<int>(k) % figure.cols;
      const double x0 = c * cw, y1 = 1.0 - top - r * ch;
      DrawAxes(*pls, figure.axes[k], x0 + left, x0 + cw - right, y1 - ch + bottom, y1 - above,
               figure.shared_legend ? &shared : nullptr);
    }
    if (figure.shared_legend && !shared.text.empty())
      DrawStrip(*pls, shared, 1.0 - top, 1.0 - title);
    return 0;
  } catch (const std::exception& e) {
    *error = e.what();
    return 1;
  }
}
