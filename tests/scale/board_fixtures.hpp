#pragma once
#include "ttool/scale/board.hpp"

namespace ttool::scale::test {

inline BoardSpec spec_of(BoardLayout layout, int rows, int cols, double square, double marker) {
  BoardSpec s;
  s.layout = layout;
  s.rows = rows;
  s.cols = cols;
  s.square_mm = square;
  s.marker_mm = marker;
  return s;
}

}  // namespace ttool::scale::test
