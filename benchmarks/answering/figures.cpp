#include "figures.hpp"

#include <algorithm>

#include "qaview/render/map_render.hpp"

namespace qaview::experiment::bench {

namespace {

const render::Rgb kBlack{0, 0, 0}, kGreen{60, 170, 75}, kOrange{240, 150, 40}, kGrey{170, 170, 170};

void fill(render::Image& img, int x0, int y0, int x1, int y1, render::Rgb c) {
  for (int y = std::max(0, y0); y < std::min(img.height(), y1); ++y)
    for (int x = std::max(0, x0); x < std::min(img.width(), x1); ++x) img.set(x, y, c);
}

}  // namespace

render::Image grid_figure(const std::vector<GridColumn>& columns) {
  const int w = 320, h = 240, pad = 6, head = 40, side = 50;
  const int n = static_cast<int>(columns.size());
  render::Image fig(side + pad + n * (w + pad), head + pad + 4 * (h + pad), {255, 255, 255});
  const char* rows[] = {"YES", "YES", "NO", "NO"};
  for (int row = 0; row < 4; ++row)
    render::draw_text(fig, 6, head + pad + row * (h + pad) + h / 2, rows[row], kBlack, 3);
  for (int c = 0; c < n; ++c) {
    const auto& col = columns[static_cast<std::size_t>(c)];
    const int x = side + pad + c * (w + pad);
    render::draw_text(fig, x, 6, col.question, kBlack, 3);
    render::draw_text(fig, x, 26, col.descriptor, kBlack, 2);
    for (int row = 0; row < 4; ++row) {
      const auto& images = row < 2 ? col.yes : col.no;
      const int y = head + pad + row * (h + pad);
      const auto k = static_cast<std::size_t>(row % 2);
      if (k < images.size()) {
        fig.paste(images[k].image.resized(w, h), x, y);
        if (!images[k].caption.empty()) {  // the verdict in a band at the bottom of the cell
          fill(fig, x, y + h - 22, x + w, y + h, {255, 255, 255});
          render::draw_text(fig, x + 4, y + h - 18, images[k].caption, kBlack, 3);
        }
      } else
        fill(fig, x, y, x + w, y + h, {225, 225, 225});
    }
  }
  return fig;
}

render::Image bars_figure(const std::vector<Record>& records, const std::vector<std::string>& methods) {
  const auto t = tally(records);
  std::vector<std::string> order;
  for (const auto& [q, by] : t)
    if (q != "all") order.push_back(q);
  order.push_back("all");
  const int bar = 26, gap = 4, group_gap = 34, h = 300, top = 50, bottom = 50, left = 40;
  const int group_w = static_cast<int>(methods.size()) * (bar + gap);
  const int width = left + static_cast<int>(order.size()) * (group_w + group_gap) + 10;
  render::Image img(width, top + h + bottom, {255, 255, 255});
  // Legend.
  const std::pair<const char*, render::Rgb> legend[] = {
      {"DECISIVE", kGreen}, {"NOT DECISIVE", kOrange}, {"UNANSWERABLE BY THE ORACLE", kGrey}};
  int lx = left;
  for (const auto& [name, colour] : legend) {
    fill(img, lx, 10, lx + 14, 24, colour);
    render::draw_text(img, lx + 20, 12, name, kBlack, 2);
    lx += 20 + render::text_width(name, 2) + 24;
  }
  // Axis: 0, 50 and 100 % of the runs.
  for (int p = 0; p <= 100; p += 50) {
    const int y = top + h - h * p / 100;
    render::draw_text(img, 2, y - 5, std::to_string(p), kBlack, 2);
    for (int x = left - 4; x < width - 10; x += 4) img.set(x, y, {200, 200, 200});
  }
  int x = left;
  for (const auto& q : order) {
    const auto& by = t.at(q);
    for (const auto& m : methods) {
      const auto it = by.find(m);
      if (it != by.end() && it->second.runs > 0) {
        const Tally& v = it->second;
        const double scale = static_cast<double>(h) / v.runs;
        int y = top + h;
        auto stack = [&](int count, render::Rgb c) {
          const int px = static_cast<int>(count * scale + 0.5);
          fill(img, x, y - px, x + bar, y, c);
          y -= px;
        };
        stack(v.decisive_answerable, kGreen);
        stack(v.answerable - v.decisive_answerable, kOrange);
        stack(v.runs - v.answerable, kGrey);
      }
      // A letter under its bar: Q(aview), S(ure), E(xact), P(rior-only), N(earest), O(racle).
      const std::string initial = m == "qaview_sure" ? "S"
                                  : m == "qaview_sure_exact"
                                      ? "E"
                                      : std::string(1, static_cast<char>(m.empty() ? ' ' : m[0] - 'a' + 'A'));
      render::draw_text(img, x + bar / 2 - 3, top + h + 6, initial, kBlack, 2);
      x += bar + gap;
    }
    render::draw_text(img, x - group_w + group_w / 2 - render::text_width(q, 3) / 2 - gap, top + h + 24, q, kBlack, 3);
    x += group_gap;
  }
  for (int xx = left - 4; xx < width - 10; ++xx) img.set(xx, top + h, kBlack);
  return img;
}

}  // namespace qaview::experiment::bench
