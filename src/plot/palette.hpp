// The figures' palette, shared by the loader (PaletteColour) and the PLplot module (drawing).
#pragma once

namespace pbtune::plot {

// The tab10 palette: distinct, readable on white, and told apart by most colour-blind readers.
constexpr int kPalette[10][3] = {{31, 119, 180},  {214, 39, 40}, {44, 160, 44},   {255, 127, 14},
                                 {148, 103, 189}, {140, 86, 75}, {227, 119, 194}, {127, 127, 127},
                                 {188, 189, 34},  {23, 190, 207}};

}  // namespace pbtune::plot
