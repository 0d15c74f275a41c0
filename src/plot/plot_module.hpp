// The boundary between pbtune_plot (no PLplot; linked into the CLI) and the plot module
// pbtune_plot_plplot.so (PLplot), which the CLI loads with dlopen only when a command draws. Both
// sides are built from the same tree by the same compiler, so a Figure passes by pointer.
#pragma once

#include <string>

#include "pbtune/plot/plot.hpp"

// The module's file name; the loader looks for it (plot.hpp, CheckPlotDevice) in
// $PBTUNE_PLOT_MODULE (a full path), else next to the executable, else in the install tree's
// <libdir>/pbtune.
#define PBTUNE_PLOT_MODULE_FILE "pbtune_plot_plplot.so"
#define PBTUNE_PLOT_DRAW_SYMBOL "pbtune_plot_draw"

// Draws the figure with PLplot's `device` ("svg", "pngcairo") to `file`: 0, or 1 with the reason
// in *error.
extern "C" {
using PbtunePlotDraw = int (*)(const pbtune::plot::Figure* figure, const char* device,
                               const char* file, std::string* error);
}
