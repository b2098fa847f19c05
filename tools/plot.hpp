// SPDX-License-Identifier: GPL-3.0-or-later
// Charts drawn into an RGB shadow::Image (write it with shadow::write_png): a line chart and a
// stacked bar chart, with ticks, labels, a title and a legend in a built-in 5x8 bitmap font.
// Used by `shadowkit bench` for the papers' figures; no anti-aliasing, readable at 1x.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "shadow/image.hpp"

namespace plot {

struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb&) const = default;
};

inline constexpr Rgb kBackground{255, 255, 255};
inline constexpr Rgb kInk{30, 30, 30};

// The i-th colour of a fixed palette of distinct, saturated colours (wraps around). None of
// them is kBackground, kInk or the grid grey, so a test can find a series by its colour.
Rgb palette_color(size_t index);

// ---- Text: the bitmap font (glyphs in plot_font.cpp) ----

// Glyph cell: 5x8 pixels (row 7 holds descenders) plus one column of spacing, times `scale`.
inline constexpr int kGlyphWidth = 5;
inline constexpr int kGlyphHeight = 8;
inline constexpr int kGlyphAdvance = kGlyphWidth + 1;

// Width and height in pixels of `text` on one line at `scale`.
int text_width(std::string_view text, int scale);
inline int text_height(int scale) {
  return kGlyphHeight * scale;
}

// Draws printable ASCII (others as '?') with its top-left corner at (x, y); pixels outside
// the image are clipped. `vertical` turns the text 90 degrees counter-clockwise (reading
// bottom to top, as a y-axis label): (x, y) is then the top-left of the turned box.
void draw_text(shadow::Image& image, int x, int y, std::string_view text, Rgb color, int scale,
               bool vertical = false);

// ---- Charts ----

struct Axis {
  std::string label;
  bool log2 = false;          // logarithmic, ticks at powers of two (resolutions)
  std::optional<double> min;  // default: from the data (linear y axes include 0)
  std::optional<double> max;
};

struct Series {
  std::string name;                               // legend entry
  std::vector<std::pair<double, double>> points;  // (x, y), drawn in this order
  std::optional<Rgb> color;                       // default: palette_color(index in the chart)
  bool right_axis = false;                        // against LineChart::y_right
  bool dashed = false;                            // e.g. a reference line
};

struct LineChart {
  std::string title;
  Axis x;
  Axis y;
  std::optional<Axis> y_right;  // a second y axis, for series with right_axis
  std::vector<Series> series;
  int width = 900;
  int height = 540;
  int scale = 2;  // font scale
};

struct Bar {
  std::string label;                                     // under the bar
  std::vector<std::pair<std::string, double>> segments;  // stacked bottom to top; >= 0
  std::optional<double> total;  // printed above the bar; default: the segments' sum
};

// One bar per entry of `bars`, centred in equal slots across the plot area, left to right.
struct StackedBarChart {
  std::string title;
  std::string y_label;
  std::vector<Bar> bars;
  int width = 900;
  int height = 540;
  int scale = 2;
};

// A rectangle in pixels: [left, right) x [top, bottom), row 0 at the top.
struct Rect {
  int left = 0, top = 0, right = 0, bottom = 0;
};

// Where draw() puts the axes' box (inside it: grid, series, bars; outside: labels, legend).
Rect plot_area(const LineChart& chart);
Rect plot_area(const StackedBarChart& chart);

// A segment name's colour in a StackedBarChart: palette_color of the order in which names
// first appear, bars left to right, so one name has one colour in every bar.
std::vector<std::string> segment_names(const StackedBarChart& chart);

// The label of an axis tick at `value` on an axis of ticks `step` apart: as many decimals as
// the step needs, and steps of 1000 or more in k, M or G ("1.5k", "400M").
std::string tick_label(double value, double step);

// Draws the chart (RGB, chart.width x chart.height). Never fails: a chart without data gets
// its axes, title and "no data"; non-finite values and points outside a log axis's domain
// (x <= 0) are skipped.
shadow::Image draw(const LineChart& chart);
shadow::Image draw(const StackedBarChart& chart);

}  // namespace plot
