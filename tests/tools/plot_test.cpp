// SPDX-License-Identifier: GPL-3.0-or-later
// The chart module of tools/: what a reader of the figures relies on. Series land where
// their values say, log axes space powers of two evenly, bars are as tall as their totals,
// colours mean one thing per chart, and every glyph of the font is drawn and distinct.
#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "plot.hpp"

namespace {

using plot::Rgb;

Rgb pixel(const shadow::Image& image, int x, int y) {
  const uint8_t* p = &image.pixels[(static_cast<size_t>(y) * image.width + x) * image.channels];
  return {p[0], p[1], p[2]};
}

// Pixels of `color` inside `r`.
int count(const shadow::Image& image, const plot::Rect& r, Rgb color) {
  int n = 0;
  for (int y = r.top; y < r.bottom; ++y) {
    for (int x = r.left; x < r.right; ++x) n += pixel(image, x, y) == color;
  }
  return n;
}

double mean_row(const shadow::Image& image, const plot::Rect& r, Rgb color) {
  double sum = 0.0;
  int n = 0;
  for (int y = r.top; y < r.bottom; ++y) {
    for (int x = r.left; x < r.right; ++x) {
      if (pixel(image, x, y) == color) {
        sum += y;
        ++n;
      }
    }
  }
  return n ? sum / n : -1.0;
}

plot::Rect whole(const shadow::Image& image) {
  return {0, 0, image.width, image.height};
}

constexpr Rgb kRed{200, 0, 0};
constexpr Rgb kBlue{0, 0, 200};

plot::LineChart two_series() {
  return {.title = "Two series",
          .x = {.label = "x"},
          .y = {.label = "y"},
          .series = {{.name = "high", .points = {{0, 8}, {1, 9}, {2, 10}}, .color = kRed},
                     {.name = "low", .points = {{0, 1}, {1, 2}, {2, 1}}, .color = kBlue}}};
}

TEST(LineChart, SeriesAreDrawnInThePlotAreaWhereTheirValuesSay) {
  const plot::LineChart chart = two_series();
  const shadow::Image image = plot::draw(chart);
  ASSERT_EQ(image.width, 900);
  ASSERT_EQ(image.height, 540);
  ASSERT_EQ(image.pixels.size(), 900u * 540u * 3u);
  const plot::Rect area = plot::plot_area(chart);
  ASSERT_LT(area.left, area.right);
  ASSERT_LT(area.top, area.bottom);
  EXPECT_GT(count(image, area, kRed), 100);
  EXPECT_GT(count(image, area, kBlue), 100);
  // Larger values are higher up: smaller rows.
  EXPECT_LT(mean_row(image, area, kRed), mean_row(image, area, kBlue));
  // The high series (8..10 on an axis from 0 to about 10) stays in the top third.
  EXPECT_LT(mean_row(image, area, kRed), area.top + (area.bottom - area.top) / 3.0);
}

TEST(LineChart, LegendShowsEachSeriesColourAboveThePlot) {
  const plot::LineChart chart = two_series();
  const shadow::Image image = plot::draw(chart);
  const plot::Rect above{0, 0, image.width, plot::plot_area(chart).top};
  EXPECT_GT(count(image, above, kRed), 0);
  EXPECT_GT(count(image, above, kBlue), 0);
  EXPECT_GT(count(image, above, plot::kInk), 0) << "title and legend text";
}

// Columns where `color` runs taller than a line: the markers' centres.
std::vector<double> marker_columns(const shadow::Image& image, const plot::Rect& area, Rgb color) {
  std::vector<double> centres;
  int start = -1;
  for (int x = area.left; x <= area.right; ++x) {
    int tall = 0;
    for (int y = area.top; x < area.right && y < area.bottom; ++y) {
      tall += pixel(image, x, y) == color;
    }
    if (tall >= 10 && start < 0) start = x;
    if (tall < 10 && start >= 0) {
      centres.push_back((start + x - 1) / 2.0);
      start = -1;
    }
  }
  return centres;
}

TEST(LineChart, Log2AxisSpacesPowersOfTwoEvenly) {
  const plot::LineChart chart{
      .x = {.label = "resolution", .log2 = true},
      .y = {.label = "overdraw"},
      .series = {{.name = "flat", .points = {{256, 1}, {512, 1}, {2048, 1}}, .color = kRed}}};
  const shadow::Image image = plot::draw(chart);
  const std::vector<double> x = marker_columns(image, plot::plot_area(chart), kRed);
  ASSERT_EQ(x.size(), 3u);
  // 256 -> 512 is one octave, 512 -> 2048 two.
  EXPECT_NEAR((x[2] - x[1]) / (x[1] - x[0]), 2.0, 0.05);
}

TEST(LineChart, RightAxisSeriesUsesItsOwnScale) {
  // The same shape on both axes: with its own scale, the right series lands where the left
  // one would be drawn alone.
  plot::LineChart chart{
      .x = {.label = "x"},
      .y = {.label = "small"},
      .y_right = plot::Axis{.label = "large"},
      .series = {
          {.name = "small", .points = {{0, 1}, {1, 2}}, .color = kRed},
          {.name = "large", .points = {{0, 1000}, {1, 2000}}, .color = kBlue, .right_axis = true}}};
  // Heights as fractions of each chart's own box: the right axis's labels size the box.
  const auto height = [](const plot::LineChart& c, Rgb color) {
    const plot::Rect area = plot::plot_area(c);
    return (area.bottom - mean_row(plot::draw(c), area, color)) / (area.bottom - area.top);
  };
  const double both = height(chart, kBlue);
  chart.series[1].points.clear();
  const double alone = height(chart, kRed);
  EXPECT_GT(alone, 0.2);
  EXPECT_NEAR(both, alone, 0.01);
  // On one shared axis instead, the small series is squashed onto the bottom of the box.
  chart.series[1].points = {{0, 1000}, {1, 2000}};
  chart.series[1].right_axis = false;
  const plot::Rect shared = plot::plot_area(chart);
  EXPECT_GT(mean_row(plot::draw(chart), shared, kRed),
            shared.bottom - 0.05 * (shared.bottom - shared.top));
}

TEST(LineChart, NoDataStillDrawsAFrame) {
  const plot::LineChart chart{.title = "empty", .x = {.log2 = true}, .width = 300, .height = 200};
  const shadow::Image image = plot::draw(chart);
  EXPECT_EQ(image.width, 300);
  EXPECT_GT(count(image, whole(image), plot::kInk), 100);
}

TEST(StackedBarChart, BarHeightsFollowTheirTotalsAndColoursFollowNames) {
  const plot::StackedBarChart chart{
      .title = "passes",
      .y_label = "ms",
      .bars = {{.label = "one", .segments = {{"a", 0.5}, {"b", 0.5}}},
               {.label = "three", .segments = {{"a", 1.0}, {"c", 2.0}}},
               {.label = "two", .segments = {{"b", 1.5}, {"a", 0.5}}}}};
  EXPECT_EQ(plot::segment_names(chart), (std::vector<std::string>{"a", "b", "c"}));
  const shadow::Image image = plot::draw(chart);
  const plot::Rect area = plot::plot_area(chart);
  const int slot = (area.right - area.left) / 3;
  std::vector<int> tops;
  for (int i = 0; i < 3; ++i) {
    const int x = area.left + slot * i + slot / 2;
    int top = area.bottom;
    for (int y = area.bottom - 2; y > area.top; --y) {
      const Rgb p = pixel(image, x, y);
      if (p == plot::palette_color(0) || p == plot::palette_color(1) ||
          p == plot::palette_color(2)) {
        top = y;
      }
    }
    tops.push_back(top);
  }
  // Taller bars reach smaller rows: "three" > "two" > "one".
  EXPECT_LT(tops[1], tops[2]);
  EXPECT_LT(tops[2], tops[0]);
  // Bar "two" (total 2) is twice as tall as bar "one" (total 1).
  EXPECT_NEAR(area.bottom - 1 - tops[2], 2.0 * (area.bottom - 1 - tops[0]), 3.0);
  // "b" has the second colour in the first and the last bar; "c" only in the middle one.
  const auto column = [&](int i) {
    const int x = area.left + slot * i + slot / 2;
    return plot::Rect{x, area.top, x + 1, area.bottom};
  };
  EXPECT_GT(count(image, column(0), plot::palette_color(1)), 0);
  EXPECT_GT(count(image, column(2), plot::palette_color(1)), 0);
  EXPECT_EQ(count(image, column(0), plot::palette_color(2)), 0);
  EXPECT_GT(count(image, column(1), plot::palette_color(2)), 0);
}

shadow::Image glyph_image(char c) {
  shadow::Image image{.width = 6, .height = 8, .channels = 3};
  image.pixels.assign(6 * 8 * 3, 255);
  plot::draw_text(image, 0, 0, std::string(1, c), plot::kInk, 1);
  return image;
}

TEST(Font, EveryPrintableGlyphIsDrawnAndDistinct) {
  // As strings: GCC 12 misreports std::set<std::vector<uint8_t>> (-Wstringop-overread).
  std::set<std::string> seen;
  for (char c = '!'; c <= '~'; ++c) {
    const shadow::Image image = glyph_image(c);
    EXPECT_GT(count(image, whole(image), plot::kInk), 0) << c;
    EXPECT_TRUE(seen.insert(std::string(image.pixels.begin(), image.pixels.end())).second)
        << "'" << c << "' looks like another glyph";
  }
  EXPECT_EQ(count(glyph_image(' '), {0, 0, 6, 8}, plot::kInk), 0);
  // Characters outside printable ASCII draw as '?'.
  EXPECT_EQ(glyph_image('\x01').pixels, glyph_image('?').pixels);
}

TEST(Font, TextFitsItsMeasuredBoxAndTurnsForVerticalLabels) {
  const std::string text = "Fig 12";
  const int w = plot::text_width(text, 2), h = plot::text_height(2);
  EXPECT_EQ(w, (6 * 6 - 1) * 2);
  for (bool vertical : {false, true}) {
    SCOPED_TRACE(vertical);
    shadow::Image image{.width = 100, .height = 100, .channels = 3};
    image.pixels.assign(100 * 100 * 3, 255);
    plot::draw_text(image, 10, 10, text, plot::kInk, 2, vertical);
    const plot::Rect box =
        vertical ? plot::Rect{10, 10, 10 + h, 10 + w} : plot::Rect{10, 10, 10 + w, 10 + h};
    const int inside = count(image, box, plot::kInk);
    EXPECT_GT(inside, 0);
    EXPECT_EQ(inside, count(image, whole(image), plot::kInk)) << "ink outside the box";
  }
}

// Tick labels: the step's decimals, big steps in k, M, G.
TEST(Plot, TickLabelsReadAtAGlance) {
  EXPECT_EQ(plot::tick_label(0.0, 0.5), "0.0");
  EXPECT_EQ(plot::tick_label(1.5, 0.5), "1.5");
  EXPECT_EQ(plot::tick_label(40.0, 20.0), "40");
  EXPECT_EQ(plot::tick_label(1500.0, 500.0), "1500");
  EXPECT_EQ(plot::tick_label(1500.0, 1000.0), "2k");
  EXPECT_EQ(plot::tick_label(2.5e6, 5e5), "2500k");
  EXPECT_EQ(plot::tick_label(4e8, 2e8), "400M");
  EXPECT_EQ(plot::tick_label(1.5e9, 5e8), "1500M");
  EXPECT_EQ(plot::tick_label(3e9, 1e9), "3G");
  EXPECT_EQ(plot::tick_label(0.0, 2e8), "0");
  EXPECT_EQ(plot::tick_label(-0.0, 1.0), "0");
}

}  // namespace
