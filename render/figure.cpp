#include "render/figure.h"

#include <algorithm>
#include <stdexcept>

namespace shakebox::render {

namespace {

double titleBand(const Figure& f) {
  return f.title.empty() ? 0.0 : 1.6 * f.style.title_px;
}

}  // namespace

Figure::Figure(int rows, int cols) : rows_(rows), cols_(cols) {
  if (rows <= 0 || cols <= 0) {
    throw std::invalid_argument("figure grid " + std::to_string(rows) + "x" + std::to_string(cols) +
                                " needs at least one row and column");
  }
  panels_.resize(static_cast<std::size_t>(rows * cols));
}

Axes& Figure::panel(int row, int col) {
  return const_cast<Axes&>(static_cast<const Figure&>(*this).panel(row, col));
}

const Axes& Figure::panel(int row, int col) const {
  if (row < 0 || row >= rows_ || col < 0 || col >= cols_) {
    throw std::out_of_range("figure panel (" + std::to_string(row) + ", " + std::to_string(col) +
                            ") is outside the " + std::to_string(rows_) + "x" +
                            std::to_string(cols_) + " grid");
  }
  return panels_[static_cast<std::size_t>(row * cols_ + col)];
}

std::string Figure::letter(int index) {
  std::string name;
  for (int i = index; i >= 0; i = i / 26 - 1) name.insert(name.begin(), char('a' + i % 26));
  return "(" + name + ")";
}

std::vector<Rect> Figure::cells(const Canvas&, const Rect& area) const {
  const Rect grid = area.inset(0.0, titleBand(*this), 0.0, 0.0);
  const double w = (grid.w - gap_px * (cols_ - 1)) / cols_;
  const double h = (grid.h - gap_px * (rows_ - 1)) / rows_;
  std::vector<Rect> out;
  for (int r = 0; r < rows_; ++r) {
    for (int c = 0; c < cols_; ++c) {
      out.push_back({grid.x + c * (w + gap_px), grid.y + r * (h + gap_px), w, h});
    }
  }
  return out;
}

std::vector<AxesLayout> Figure::draw(Canvas& canvas, const std::optional<Rect>& area) const {
  const Rect whole = area ? *area : canvas.bounds();
  const std::vector<Rect> cell = cells(canvas, whole);
  std::vector<Margins> m(panels_.size());
  for (std::size_t i = 0; i < panels_.size(); ++i) {
    m[i] = measureMargins(canvas, panels_[i], style);
    // Room for the letter above the frame when the panel has no title.
    if (panel_letters) m[i].top = std::max(m[i].top, style.outer_px + 1.4 * style.title_px);
  }
  std::vector<Margins> aligned = m;
  for (int r = 0; r < rows_; ++r) {
    for (int c = 0; c < cols_; ++c) {
      Margins& a = aligned[std::size_t(r * cols_ + c)];
      for (int k = 0; k < rows_; ++k) {  // same column
        a.left = std::max(a.left, m[std::size_t(k * cols_ + c)].left);
        a.right = std::max(a.right, m[std::size_t(k * cols_ + c)].right);
      }
      for (int k = 0; k < cols_; ++k) {  // same row
        a.top = std::max(a.top, m[std::size_t(r * cols_ + k)].top);
        a.bottom = std::max(a.bottom, m[std::size_t(r * cols_ + k)].bottom);
      }
    }
  }
  if (!title.empty()) {
    canvas.text({whole.x + 0.5 * whole.w, whole.y + style.outer_px}, title,
                {style.title_px, colors::kBlack, HAlign::Center, VAlign::Top});
  }
  std::vector<AxesLayout> layouts;
  for (std::size_t i = 0; i < panels_.size(); ++i) {
    layouts.push_back(drawAxes(canvas, cell[i], panels_[i], style, aligned[i]));
    if (panel_letters) {
      canvas.text(
          {cell[i].x + style.outer_px, cell[i].y + style.outer_px}, letter(int(i)),
          {style.title_px, colors::kBlack, HAlign::Left, VAlign::Top, 0.0, FontWeight::Bold});
    }
  }
  return layouts;
}

}  // namespace shakebox::render
