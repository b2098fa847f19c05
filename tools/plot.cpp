// SPDX-License-Identifier: GPL-3.0-or-later
#include "plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace plot {
namespace {

constexpr Rgb kGrid{225, 225, 225};
constexpr int kPad = 10;  // outer margin and the gap between blocks, at scale 1
constexpr int kTick = 5;  // tick mark length, at scale 1

// ---- Pixels ----

shadow::Image blank(int width, int height) {
  shadow::Image image{.width = std::max(width, 1), .height = std::max(height, 1), .channels = 3};
  image.pixels.resize(static_cast<size_t>(image.width) * image.height * 3);
  for (size_t i = 0; i < image.pixels.size(); i += 3) {
    image.pixels[i] = kBackground.r;
    image.pixels[i + 1] = kBackground.g;
    image.pixels[i + 2] = kBackground.b;
  }
  return image;
}

void fill_rect(shadow::Image& image, int x0, int y0, int x1, int y1, Rgb color) {
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, image.width);
  y1 = std::min(y1, image.height);
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      uint8_t* p = &image.pixels[(static_cast<size_t>(y) * image.width + x) * 3];
      p[0] = color.r;
      p[1] = color.g;
      p[2] = color.b;
    }
  }
}

void hline(shadow::Image& image, int x0, int x1, int y, Rgb color, int thickness = 1) {
  fill_rect(image, x0, y, x1, y + thickness, color);
}
void vline(shadow::Image& image, int x, int y0, int y1, Rgb color, int thickness = 1) {
  fill_rect(image, x, y0, x + thickness, y1, color);
}

// Bresenham with a square brush; `dash` > 0 draws `dash` steps on, `dash` / 2 off, with the
// phase carried across the segments of one polyline so a dashed series looks even.
void line(shadow::Image& image, int x0, int y0, int x1, int y1, Rgb color, int brush, int dash,
          int& phase) {
  const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  int err = dx + dy;
  const int half = brush / 2;
  for (;;) {
    const bool on = dash <= 0 || phase % (dash + dash / 2) < dash;
    if (on) fill_rect(image, x0 - half, y0 - half, x0 - half + brush, y0 - half + brush, color);
    ++phase;
    if (x0 == x1 && y0 == y1) break;
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x0 += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y0 += sy;
    }
  }
}

// ---- Axes: range, ticks, mapping ----

struct Ticks {
  double lo = 0.0, hi = 1.0;  // the axis range (tick-aligned)
  bool log2 = false;
  std::vector<double> values;
  std::vector<std::string> labels;
};

}  // namespace

std::string tick_label(double value, double step) {
  // Steps of a thousand and more read in k, M, G: "400M", not "400000000".
  const char* suffix = "";
  double unit = 1.0;
  for (const auto& [scale, name] : {std::pair{1e9, "G"}, {1e6, "M"}, {1e3, "k"}}) {
    if (step >= scale) {
      unit = scale;
      suffix = name;
      break;
    }
  }
  value /= unit;
  step /= unit;
  char text[32];
  const int decimals =
      step >= 1.0 - 1e-9 ? 0 : std::min(6, static_cast<int>(-std::floor(std::log10(step))));
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  std::string out = std::string(text) == "-0" ? "0" : text;
  return out == "0" ? out : out + suffix;
}

namespace {

// The smallest 1, 2 or 5 times a power of ten that spans `range` in at most `target` + 1
// steps: about `target` ticks, never a range much larger than the data.
double nice_step(double range, int target) {
  const double magnitude = std::pow(10.0, std::floor(std::log10(range / target)));
  for (double m : {1.0, 2.0, 5.0}) {
    if (range / (m * magnitude) <= target + 1) return m * magnitude;
  }
  return 10.0 * magnitude;
}

Ticks linear_ticks(double lo, double hi) {
  if (!(hi > lo)) hi = lo + 1.0;
  const double step = nice_step(hi - lo, 5);
  Ticks t;
  t.lo = std::floor(lo / step + 1e-9) * step;
  t.hi = std::ceil(hi / step - 1e-9) * step;
  for (double v = t.lo; v <= t.hi + step * 1e-6; v += step) {
    t.values.push_back(v);
    t.labels.push_back(tick_label(v, step));
  }
  return t;
}

Ticks log2_ticks(double lo, double hi) {
  Ticks t;
  t.log2 = true;
  int e0 = static_cast<int>(std::floor(std::log2(lo) + 1e-9));
  int e1 = static_cast<int>(std::ceil(std::log2(hi) - 1e-9));
  if (e1 <= e0) {
    --e0;
    ++e1;
  }
  // A quarter octave beyond the outer ticks keeps the end points off the box.
  t.lo = std::exp2(e0 - 0.25);
  t.hi = std::exp2(e1 + 0.25);
  // At most about eight labels; powers of two from 2^10 up as K and M (sample counts).
  const int every = std::max(1, (e1 - e0 + 8) / 8);
  for (int e = e0; e <= e1; e += every) {
    const double v = std::exp2(e);
    t.values.push_back(v);
    if (e >= 20) {
      t.labels.push_back(std::to_string(1 << (e - 20)) + "M");
    } else if (e >= 10) {
      t.labels.push_back(std::to_string(1 << (e - 10)) + "K");
    } else {
      t.labels.push_back(tick_label(v, e >= 0 ? 1.0 : v));
    }
  }
  return t;
}

bool drawable(double v, bool log2) {
  return std::isfinite(v) && (!log2 || v > 0.0);
}

// The ticks of `axis` over the values in `data` (non-drawable ones ignored). Linear y axes
// start at 0 unless the data are negative: overdraw, times and percentages read from 0.
Ticks axis_ticks(const Axis& axis, const std::vector<double>& data, bool include_zero) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : data) {
    if (!drawable(v, axis.log2)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (!(lo <= hi)) lo = hi = axis.log2 ? 1.0 : 0.0;
  if (include_zero && !axis.log2) lo = std::min(lo, 0.0);
  // Headroom above the largest value, so its marker or bar label is not cut by the box.
  if (include_zero && !axis.log2 && hi > 0.0) hi *= 1.05;
  if (axis.min && drawable(*axis.min, axis.log2)) lo = *axis.min;
  if (axis.max && drawable(*axis.max, axis.log2)) hi = *axis.max;
  return axis.log2 ? log2_ticks(lo, hi) : linear_ticks(lo, hi);
}

double axis_fraction(const Ticks& t, double v) {
  if (t.log2) return (std::log2(v) - std::log2(t.lo)) / (std::log2(t.hi) - std::log2(t.lo));
  return (v - t.lo) / (t.hi - t.lo);
}

int map_x(const Rect& area, const Ticks& t, double v) {
  return area.left +
         static_cast<int>(std::lround(axis_fraction(t, v) * (area.right - 1 - area.left)));
}
int map_y(const Rect& area, const Ticks& t, double v) {
  return area.bottom - 1 -
         static_cast<int>(std::lround(axis_fraction(t, v) * (area.bottom - 1 - area.top)));
}

int widest_label(const Ticks& t, int scale) {
  int w = 0;
  for (const std::string& label : t.labels) w = std::max(w, text_width(label, scale));
  return w;
}

// ---- Legend: entries in rows under the title, wrapped to the image width ----

struct LegendEntry {
  std::string text;
  Rgb color;
  bool dashed = false;
};

int swatch_width(int scale) {
  return 10 * scale;
}

// Rows of entry indices that fit within `width` pixels.
std::vector<std::vector<size_t>> legend_rows(const std::vector<LegendEntry>& entries, int width,
                                             int scale) {
  std::vector<std::vector<size_t>> rows;
  int x = 0;
  for (size_t i = 0; i < entries.size(); ++i) {
    const int w = swatch_width(scale) + 3 * scale + text_width(entries[i].text, scale);
    if (rows.empty() || (x > 0 && x + w > width)) {
      rows.emplace_back();
      x = 0;
    }
    rows.back().push_back(i);
    x += w + 8 * scale;
  }
  return rows;
}

int legend_row_height(int scale) {
  return text_height(scale) + 4 * scale;
}

void draw_legend(shadow::Image& image, const std::vector<LegendEntry>& entries, int top,
                 int scale) {
  const int width = image.width - 2 * kPad * scale;
  int y = top;
  for (const std::vector<size_t>& row : legend_rows(entries, width, scale)) {
    int x = kPad * scale;
    for (size_t i : row) {
      const LegendEntry& e = entries[i];
      const int mid = y + text_height(scale) / 2;
      int phase = 0;
      line(image, x, mid, x + swatch_width(scale) - 1, mid, e.color, 2 * scale,
           e.dashed ? 3 * scale : 0, phase);
      fill_rect(image, x + swatch_width(scale) / 2 - 2 * scale, mid - 2 * scale,
                x + swatch_width(scale) / 2 + 2 * scale, mid + 2 * scale, e.color);
      x += swatch_width(scale) + 3 * scale;
      draw_text(image, x, y, e.text, kInk, scale);
      x += text_width(e.text, scale) + 8 * scale;
    }
    y += legend_row_height(scale);
  }
}

// ---- Frame: title, legend, axes box, y ticks (shared by both charts) ----

struct Frame {
  Rect area;
  int legend_top = 0;
};

// Top: title and legend; left: y label and tick labels; right: the second axis or a pad;
// bottom: x tick labels and the x label.
Frame layout(int width, int height, int scale, const std::vector<LegendEntry>& legend,
             int left_labels, int right_labels, bool x_label) {
  const int pad = kPad * scale;
  const int th = text_height(scale);
  Frame f;
  f.legend_top = pad + th + pad;
  const int legend_rows_count =
      static_cast<int>(legend_rows(legend, width - 2 * pad, scale).size());
  f.area.top = f.legend_top + legend_rows_count * legend_row_height(scale) + pad / 2;
  f.area.left = pad + th + pad + left_labels + kTick * scale + 2 * scale;
  f.area.right = width - (right_labels > 0 ? right_labels + th + 2 * pad + kTick * scale : 2 * pad);
  f.area.bottom = height - (pad + (x_label ? th + pad : 0) + th + kTick * scale + 2 * scale);
  // Tiny images still get a non-empty box.
  f.area.right = std::max(f.area.right, f.area.left + 2);
  f.area.bottom = std::max(f.area.bottom, f.area.top + 2);
  return f;
}

void draw_centered(shadow::Image& image, int center_x, int y, const std::string& text, Rgb color,
                   int scale) {
  draw_text(image, center_x - text_width(text, scale) / 2, y, text, color, scale);
}

// A title too wide for the image is drawn smaller rather than cut off.
void draw_title(shadow::Image& image, const std::string& title, int scale) {
  int title_scale = scale;
  while (title_scale > 1 && text_width(title, title_scale) > image.width - 2 * kPad) --title_scale;
  const int y = kPad * scale + (text_height(scale) - text_height(title_scale)) / 2;
  draw_centered(image, image.width / 2, y, title, kInk, title_scale);
}

// Grid lines and tick labels of a y axis on the left (right = false) or right side.
void draw_y_axis(shadow::Image& image, const Rect& area, const Ticks& t, const std::string& label,
                 bool right, bool grid, int scale) {
  const int th = text_height(scale);
  for (size_t i = 0; i < t.values.size(); ++i) {
    const int y = map_y(area, t, t.values[i]);
    if (grid) hline(image, area.left + 1, area.right - 1, y, kGrid);
    const int tick_x = right ? area.right : area.left - kTick * scale;
    hline(image, tick_x, tick_x + kTick * scale, y, kInk);
    const int w = text_width(t.labels[i], scale);
    const int x = right ? area.right + (kTick + 2) * scale : area.left - (kTick + 2) * scale - w;
    draw_text(image, x, y - th / 2, t.labels[i], kInk, scale);
  }
  if (label.empty()) return;
  const int w = text_width(label, scale);
  const int y = (area.top + area.bottom) / 2 - w / 2;
  const int x = right ? image.width - kPad * scale - th : kPad * scale;
  draw_text(image, x, y, label, kInk, scale, true);
}

void draw_box(shadow::Image& image, const Rect& area) {
  hline(image, area.left, area.right, area.top, kInk);
  hline(image, area.left, area.right, area.bottom - 1, kInk);
  vline(image, area.left, area.top, area.bottom, kInk);
  vline(image, area.right - 1, area.top, area.bottom, kInk);
}

void draw_no_data(shadow::Image& image, const Rect& area, int scale) {
  draw_centered(image, (area.left + area.right) / 2, (area.top + area.bottom) / 2, "no data", kInk,
                scale);
}

// ---- Line chart ----

Rgb series_color(const LineChart& chart, size_t i) {
  return chart.series[i].color.value_or(palette_color(i));
}

bool uses_right(const LineChart& chart, const Series& s) {
  return s.right_axis && chart.y_right.has_value();
}

std::vector<LegendEntry> line_legend(const LineChart& chart) {
  std::vector<LegendEntry> entries;
  for (size_t i = 0; i < chart.series.size(); ++i) {
    const Series& s = chart.series[i];
    entries.push_back(
        {s.name + (uses_right(chart, s) ? " (right)" : ""), series_color(chart, i), s.dashed});
  }
  return entries;
}

struct LineAxes {
  Ticks x, y, y_right;
};

LineAxes line_axes(const LineChart& chart) {
  std::vector<double> xs, ys, ys_right;
  for (const Series& s : chart.series) {
    for (const auto& [x, y] : s.points) {
      if (!drawable(x, chart.x.log2)) continue;
      xs.push_back(x);
      (uses_right(chart, s) ? ys_right : ys).push_back(y);
    }
  }
  LineAxes axes;
  axes.x = axis_ticks(chart.x, xs, false);
  axes.y = axis_ticks(chart.y, ys, true);
  if (chart.y_right) axes.y_right = axis_ticks(*chart.y_right, ys_right, true);
  return axes;
}

Frame line_layout(const LineChart& chart, const LineAxes& axes) {
  return layout(
      chart.width, chart.height, chart.scale, line_legend(chart), widest_label(axes.y, chart.scale),
      chart.y_right ? widest_label(axes.y_right, chart.scale) : 0, !chart.x.label.empty());
}

void draw_x_axis(shadow::Image& image, const Rect& area, const Ticks& t, const std::string& label,
                 int scale) {
  for (size_t i = 0; i < t.values.size(); ++i) {
    const int x = map_x(area, t, t.values[i]);
    vline(image, x, area.top + 1, area.bottom - 1, kGrid);
    vline(image, x, area.bottom, area.bottom + kTick * scale, kInk);
    draw_centered(image, x, area.bottom + (kTick + 2) * scale, t.labels[i], kInk, scale);
  }
  if (!label.empty()) {
    draw_centered(image, (area.left + area.right) / 2,
                  image.height - kPad * scale - text_height(scale), label, kInk, scale);
  }
}

// Returns whether any point was drawn.
bool draw_series(shadow::Image& image, const Rect& area, const Ticks& x_ticks, const Ticks& y_ticks,
                 const Series& s, Rgb color, int scale) {
  bool any = false;
  int phase = 0;
  std::optional<std::pair<int, int>> previous;
  for (const auto& [x, y] : s.points) {
    if (!drawable(x, x_ticks.log2) || !drawable(y, y_ticks.log2)) {
      previous.reset();  // a gap, not a line across the missing value
      continue;
    }
    const int px = map_x(area, x_ticks, x), py = map_y(area, y_ticks, y);
    if (previous) {
      line(image, previous->first, previous->second, px, py, color, 2 * scale,
           s.dashed ? 4 * scale : 0, phase);
    }
    // A dashed reference line has no data points to mark, unless it is a single point,
    // which would otherwise not show at all.
    if (!s.dashed || s.points.size() == 1) {
      fill_rect(image, px - 3 * scale, py - 3 * scale, px + 3 * scale, py + 3 * scale, color);
    }
    previous = {px, py};
    any = true;
  }
  return any;
}

// ---- Stacked bars ----

std::vector<LegendEntry> bar_legend(const StackedBarChart& chart) {
  std::vector<LegendEntry> entries;
  const std::vector<std::string> names = segment_names(chart);
  for (size_t i = 0; i < names.size(); ++i) entries.push_back({names[i], palette_color(i)});
  return entries;
}

double segments_sum(const Bar& bar) {
  double sum = 0.0;
  for (const auto& [name, value] : bar.segments) {
    if (std::isfinite(value) && value > 0.0) sum += value;
  }
  return sum;
}

double bar_total(const Bar& bar) {
  return bar.total.value_or(segments_sum(bar));
}

Ticks bar_ticks(const StackedBarChart& chart) {
  std::vector<double> heights;
  for (const Bar& bar : chart.bars) heights.push_back(std::max(segments_sum(bar), bar_total(bar)));
  return axis_ticks(Axis{}, heights, true);
}

// Bar labels as drawn: one or two lines each, at one font scale for all.
struct BarLabels {
  std::vector<std::vector<std::string>> lines;
  int scale = 1;
};

// "hybrid@1024" -> {"hybrid", "@1024"}; "a b" -> {"a", "b"}; no break point: unchanged.
std::vector<std::string> break_label(const std::string& label) {
  const size_t at = label.find_last_of("@ ");
  if (at == std::string::npos || at == 0) return {label};
  return {label.substr(0, at), label.substr(label[at] == ' ' ? at + 1 : at)};
}

int widest_line(const std::vector<std::vector<std::string>>& labels, int scale) {
  int widest = 0;
  for (const auto& lines : labels) {
    for (const std::string& line : lines) widest = std::max(widest, text_width(line, scale));
  }
  return widest;
}

// Labels wider than their slot break in two, and only then shrink: a two-line label at the
// chart's scale reads better than a one-line label at half of it.
BarLabels bar_labels(const StackedBarChart& chart, int slot) {
  BarLabels labels{.scale = chart.scale};
  for (const Bar& bar : chart.bars) labels.lines.push_back({bar.label});
  if (widest_line(labels.lines, labels.scale) <= slot) return labels;
  for (auto& lines : labels.lines) lines = break_label(lines.front());
  while (labels.scale > 1 && widest_line(labels.lines, labels.scale) > slot) --labels.scale;
  return labels;
}

bool two_lines(const BarLabels& labels) {
  return std::any_of(labels.lines.begin(), labels.lines.end(),
                     [](const auto& lines) { return lines.size() > 1; });
}

int bar_slot(const Frame& f, const StackedBarChart& chart) {
  return chart.bars.empty() ? 0
                            : (f.area.right - f.area.left) / static_cast<int>(chart.bars.size());
}

// The label lines only change the bottom margin, so the slot width of a first layout holds.
std::pair<Frame, BarLabels> bar_layout(const StackedBarChart& chart, const Ticks& y) {
  const auto with = [&](bool second_line) {
    return layout(chart.width, chart.height, chart.scale, bar_legend(chart),
                  widest_label(y, chart.scale), 0, second_line);
  };
  const Frame first = with(false);
  BarLabels labels = bar_labels(chart, bar_slot(first, chart));
  return {two_lines(labels) ? with(true) : first, std::move(labels)};
}

void draw_bar(shadow::Image& image, const Rect& area, const Ticks& y, const Bar& bar,
              const std::vector<std::string>& names, int x0, int x1, int scale) {
  double base = 0.0;
  for (const auto& [name, value] : bar.segments) {
    if (!std::isfinite(value) || value <= 0.0) continue;
    const size_t index = std::find(names.begin(), names.end(), name) - names.begin();
    const int top = map_y(area, y, base + value), bottom = map_y(area, y, base);
    fill_rect(image, x0, top, x1, bottom + 1, palette_color(index));
    base += value;
  }
  char text[32];
  const double total = bar_total(bar);
  std::snprintf(text, sizeof text, total < 10.0 ? "%.2f" : "%.1f", total);
  const int top = map_y(area, y, std::max(base, total));
  draw_centered(image, (x0 + x1) / 2, top - text_height(scale) - 2 * scale, text, kInk, scale);
}

}  // namespace

Rgb palette_color(size_t index) {
  static constexpr Rgb kPalette[] = {
      {31, 119, 180}, {255, 127, 14},  {44, 160, 44},  {214, 39, 40},  {148, 103, 189},
      {140, 86, 75},  {227, 119, 194}, {188, 189, 34}, {23, 190, 207}, {0, 0, 128},
  };
  return kPalette[index % std::size(kPalette)];
}

Rect plot_area(const LineChart& chart) {
  return line_layout(chart, line_axes(chart)).area;
}

Rect plot_area(const StackedBarChart& chart) {
  return bar_layout(chart, bar_ticks(chart)).first.area;
}

std::vector<std::string> segment_names(const StackedBarChart& chart) {
  std::vector<std::string> names;
  for (const Bar& bar : chart.bars) {
    for (const auto& [name, value] : bar.segments) {
      if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    }
  }
  return names;
}

shadow::Image draw(const LineChart& chart) {
  shadow::Image image = blank(chart.width, chart.height);
  const LineAxes axes = line_axes(chart);
  const Frame f = line_layout(chart, axes);
  draw_title(image, chart.title, chart.scale);
  draw_legend(image, line_legend(chart), f.legend_top, chart.scale);
  draw_y_axis(image, f.area, axes.y, chart.y.label, false, true, chart.scale);
  if (chart.y_right) {
    draw_y_axis(image, f.area, axes.y_right, chart.y_right->label, true, false, chart.scale);
  }
  draw_x_axis(image, f.area, axes.x, chart.x.label, chart.scale);
  bool any = false;
  for (size_t i = 0; i < chart.series.size(); ++i) {
    const Series& s = chart.series[i];
    any |= draw_series(image, f.area, axes.x, uses_right(chart, s) ? axes.y_right : axes.y, s,
                       series_color(chart, i), chart.scale);
  }
  if (!any) draw_no_data(image, f.area, chart.scale);
  // Last, so that series running along an edge do not hide the box.
  draw_box(image, f.area);
  return image;
}

shadow::Image draw(const StackedBarChart& chart) {
  shadow::Image image = blank(chart.width, chart.height);
  const Ticks y = bar_ticks(chart);
  const auto [f, labels] = bar_layout(chart, y);
  draw_title(image, chart.title, chart.scale);
  draw_legend(image, bar_legend(chart), f.legend_top, chart.scale);
  draw_y_axis(image, f.area, y, chart.y_label, false, true, chart.scale);
  if (chart.bars.empty()) draw_no_data(image, f.area, chart.scale);
  const std::vector<std::string> names = segment_names(chart);
  const int slot = bar_slot(f, chart);
  for (size_t i = 0; i < chart.bars.size(); ++i) {
    const int center = f.area.left + slot * static_cast<int>(i) + slot / 2;
    const int half = std::max(1, slot * 3 / 10);
    draw_bar(image, f.area, y, chart.bars[i], names, center - half, center + half, chart.scale);
    int line_y = f.area.bottom + (kTick + 2) * chart.scale;
    for (const std::string& line : labels.lines[i]) {
      draw_centered(image, center, line_y, line, kInk, labels.scale);
      line_y += text_height(labels.scale) + 2 * labels.scale;
    }
  }
  draw_box(image, f.area);
  return image;
}

}  // namespace plot
