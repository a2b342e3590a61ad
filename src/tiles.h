// Private: the image tiling shared by every mode (TBB, 16×16 tiles). Pixels are independent,
// so any schedule gives the same image.
#pragma once

#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

namespace fieldray {

template <class TileFn>
void parallelTiles(int width, int height, const TileFn& fn) {
  tbb::parallel_for(tbb::blocked_range2d<int>(0, height, 16, 0, width, 16), fn);
}

}  // namespace fieldray
