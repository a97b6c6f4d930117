#include "viz/plot.hpp"
#include "errors/errors.hpp"

#include <fmt/format.h>
#include <plplot.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <stdexcept>

namespace flexgrip::viz {

namespace {

std::mutex plplot_mutex;  // PLplot keeps global state

void check(const Plot& p) {
  if (p.series.empty()) throw flexgrip::InputError("plot: no data to plot");
  for (const auto& s : p.series) {
    if (s.x.size() != s.y.size() || s.x.empty())
      throw flexgrip::InputError("plot: series \"" + s.label + "\" has " + std::to_string(s.x.size()) + " x and " +
                                 std::to_string(s.y.size()) + " y values");
    if (p.log_x)
      for (double v : s.x)
        if (!(v > 0.0)) throw flexgrip::InputError("plot: series \"" + s.label + "\" has x <= 0 on a logarithmic axis");
  }
  if (p.width < 64 || p.height < 64 || p.width > 8192 || p.height > 8192)
    throw flexgrip::InputError(fmt::format("plot: {}x{} is not valid; expected 64..8192 pixels each way", p.width, p.height));
}

// colour-blind-safe series colours (Okabe–Ito)
const int palette[][3] = {{0, 114, 178}, {213, 94, 0},   {0, 158, 115}, {204, 121, 167},
                          {230, 159, 0}, {86, 180, 233}, {0, 0, 0},     {240, 228, 66}};

void draw(const Plot& p) {
  const auto xr = axis_range(p, false), yr = axis_range(p, true);
  plscol0(0, 255, 255, 255);
  plscol0(15, 0, 0, 0);
  for (int i = 0; i < 8; ++i) plscol0(1 + i, palette[i][0], palette[i][1], palette[i][2]);
  pladv(0);
  const double scale = p.height / 1200.0;
  plschr(0.0, 0.95);
  plvpor(0.12, 0.95, 0.12, 0.90);
  plwind(xr[0], xr[1], yr[0], yr[1]);
  plcol0(15);
  plwidth(1.5 * scale);
  plbox(p.log_x ? "bcnstlg" : "bcnstg", 0.0, 0, "bcnstvg", 0.0, 0);
  pllab(p.x_label.c_str(), p.y_label.c_str(), p.title.c_str());
  std::vector<PLINT> colours, line_styles, markers;
  std::vector<PLFLT> widths, scales;
  std::vector<std::string> texts;
  std::vector<PLINT> opts;
  for (std::size_t k = 0; k < p.series.size(); ++k) {
    const auto& s = p.series[k];
    std::vector<PLFLT> x(s.x), y(s.y);
    if (p.log_x)
      for (auto& v : x) v = std::log10(v);
    const PLINT colour = static_cast<PLINT>(1 + k % 8);
    plcol0(colour);
    plwidth(3.0 * scale);
    pllsty(s.dashed ? 2 : 1);
    if (s.points)
      plpoin(static_cast<PLINT>(x.size()), x.data(), y.data(), 4);
    else
      plline(static_cast<PLINT>(x.size()), x.data(), y.data());
    pllsty(1);
    opts.push_back(s.points ? PL_LEGEND_SYMBOL : PL_LEGEND_LINE);
    colours.push_back(colour);
    line_styles.push_back(s.dashed ? 2 : 1);
    widths.push_back(3.0 * scale);
    scales.push_back(1.0);
    markers.push_back(17);
    texts.push_back(s.label);
  }
  // no legend for unlabelled series (one cloud of points needs none)
  if (std::all_of(texts.begin(), texts.end(), [](const std::string& t) { return t.empty(); })) return;
  std::vector<const char*> labels;
  for (const auto& t : texts) labels.push_back(t.c_str());
  std::vector<const char*> symbols(texts.size(), "#(840)");
  std::vector<PLINT> text_colours(texts.size(), 15), nsym(texts.size(), 1);
  PLFLT w = 0, h = 0;
  plcol0(15);
  pllegend(&w, &h, PL_LEGEND_BOUNDING_BOX, PL_POSITION_INSIDE | PL_POSITION_TOP | PL_POSITION_RIGHT, 0.02, 0.02, 0.08, 0, 15, 1, 0, 0,
           static_cast<PLINT>(texts.size()), opts.data(), 0.8, 1.0, 2.0, 1.0, text_colours.data(), labels.data(), nullptr, nullptr, nullptr,
           nullptr, colours.data(), line_styles.data(), widths.data(), colours.data(), scales.data(), nsym.data(), symbols.data());
}

}  // namespace

std::vector<double> axis_range(const Plot& p, bool y) {
  double lo = 1e300, hi = -1e300;
  for (const auto& s : p.series)
    for (double v : y ? s.y : s.x) {
      if (!std::isfinite(v)) continue;
      const double w = (!y && p.log_x) ? std::log10(v) : v;
      lo = std::min(lo, w);
      hi = std::max(hi, w);
    }
  if (lo > hi) lo = 0.0, hi = 1.0;
  if (hi == lo) hi = lo + (lo == 0.0 ? 1.0 : std::abs(lo) * 0.1);
  const double margin = 0.05 * (hi - lo);
  return {lo - margin, hi + margin};
}

void plplot_draw(Image& image, const std::function<void()>& draw) {
  // PLplot's memory device writes a pixel row past the buffer at the page's top edge: give it
  // slack rows and copy the image in and out
  const int slack = 4;
  const std::size_t row = static_cast<std::size_t>(image.width) * 3;
  std::vector<std::uint8_t> buffer(row * static_cast<std::size_t>(image.height + 2 * slack), 255);
  std::copy(image.rgb.begin(), image.rgb.end(), buffer.begin() + static_cast<std::ptrdiff_t>(row * slack));
  {
    const std::lock_guard lock(plplot_mutex);
    plsdev("mem");
    plsmem(image.width, image.height, buffer.data() + row * slack);
    plspause(0);
    plinit();
    draw();
    plend();
  }
  std::copy_n(buffer.begin() + static_cast<std::ptrdiff_t>(row * slack), image.rgb.size(), image.rgb.begin());
}

Image draw_plot(const Plot& p) {
  check(p);
  Image image(p.width, p.height);
  plplot_draw(image, [&] { draw(p); });
  return image;
}

void write_plot(const Plot& p, const std::string& path) {
  if (std::filesystem::path(path).extension() != ".svg") {
    write_png(path, draw_plot(p));
    return;
  }
  check(p);
  {
    std::ofstream probe(path);
    if (!probe) throw flexgrip::IoError(path + ": cannot write the plot");
  }
  const std::lock_guard lock(plplot_mutex);
  plsdev("svg");
  plsfnam(path.c_str());
  plspage(0.0, 0.0, p.width / 2, p.height / 2, 0, 0);
  plspause(0);
  plinit();
  draw(p);
  plend();
}

}  // namespace flexgrip::viz
