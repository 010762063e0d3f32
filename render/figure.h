#pragma once
// A grid of panels (the paper's 3×2 and 3×1 arrangements) with panel letters
// (a), (b), ... in reading order. Margins are aligned: panels in one column
// share left and right margins, panels in one row share top and bottom ones,
// so that frames line up.
#include <optional>
#include <string>
#include <vector>

#include "render/canvas.h"
#include "render/plot.h"

namespace shakebox::render {

class Figure {
 public:
  // Throws std::invalid_argument when rows or cols is not positive.
  Figure(int rows, int cols);

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  // Throws std::out_of_range naming the row and column.
  Axes& panel(int row, int col);
  const Axes& panel(int row, int col) const;

  std::string title;          // above all panels
  bool panel_letters = true;  // (a), (b), ... row by row
  AxesStyle style;
  double gap_px = 8.0;  // between neighbouring panels, beyond their own margins

  // The letter of panel i in reading order: "(a)" for 0.
  static std::string letter(int index);

  // Draws every panel into `area` (default: the whole canvas); returns the
  // layout of each panel, row by row.
  std::vector<AxesLayout> draw(Canvas& canvas,
                               const std::optional<Rect>& area = std::nullopt) const;
  // The cell of each panel, row by row, inside `area`.
  std::vector<Rect> cells(const Canvas& canvas, const Rect& area) const;

 private:
  int rows_;
  int cols_;
  std::vector<Axes> panels_;
};

}  // namespace shakebox::render
