// Helpers of tests/bench/run.sh for sparse VDBs: the scattered-blob cloud, and
// the agreement of two renders' alpha.
#include <OpenImageIO/imageio.h>
#include <openvdb/openvdb.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace fieldray::bench {

/// 300 spherical blobs, 32 voxels across, at random places in [0, 2048)³: a fog volume with
/// a smooth falloff, ~5 M active voxels in a box of 8.6·10⁹ (unit voxels).
int writeBlobs(const std::string& path) {
  openvdb::initialize();
  auto grid = openvdb::FloatGrid::create(0.0f);
  grid->setName("density");
  grid->setGridClass(openvdb::GRID_FOG_VOLUME);
  auto acc = grid->getAccessor();
  std::mt19937 rng(2026);
  std::uniform_int_distribution<int> at(16, 2048 - 17);
  for (int b = 0; b < 300; ++b) {
    const openvdb::Coord c(at(rng), at(rng), at(rng));
    for (int k = -16; k < 16; ++k)
      for (int j = -16; j < 16; ++j)
        for (int i = -16; i < 16; ++i) {
          const double r = std::sqrt(double(i * i + j * j + k * k)) / 16;
          if (r < 1) acc.setValue(c.offsetBy(i, j, k), float(1 - r * r));
        }
  }
  openvdb::io::File(path).write({grid});
  std::printf("wrote %s: %llu active voxels\n", path.c_str(),
              static_cast<unsigned long long>(grid->activeVoxelCount()));
  return 0;
}

/// The median and 99th percentile of |alpha_a − alpha_b| over the pixels where either is
/// above 0.01, and the two means there. Alpha: channel "A" (fieldray) or the last channel.
int compareAlpha(const std::string& a, const std::string& b) {
  auto read = [](const std::string& path, int& w, int& h) {
    auto in = OIIO::ImageInput::open(path);
    if (!in) return std::vector<float>();
    const OIIO::ImageSpec& spec = in->spec();
    w = spec.width;
    h = spec.height;
    int c = spec.channelindex("A");
    if (c < 0) c = spec.nchannels - 1;
    std::vector<float> alpha(std::size_t(w) * h);
    in->read_image(0, 0, c, c + 1, OIIO::TypeDesc::FLOAT, alpha.data());
    return alpha;
  };
  int wa = 0, ha = 0, wb = 0, hb = 0;
  const std::vector<float> x = read(a, wa, ha), y = read(b, wb, hb);
  if (x.empty() || y.empty() || wa != wb || ha != hb) {
    std::fprintf(stderr, "compare-alpha: cannot read or sizes differ\n");
    return 1;
  }
  std::vector<double> d;
  double sa = 0, sb = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (x[i] > 0.01 || y[i] > 0.01) {
      d.push_back(std::abs(double(x[i]) - y[i]));
      sa += x[i];
      sb += y[i];
    }
  if (d.empty()) {
    std::fprintf(stderr, "compare-alpha: both images are empty\n");
    return 1;
  }
  std::sort(d.begin(), d.end());
  std::printf(
      "  alpha over %zu covered pixels: median |diff| %.2g, 99th percentile %.2g, means "
      "%.4f vs %.4f\n",
      d.size(), d[d.size() / 2], d[d.size() * 99 / 100], sa / d.size(), sb / d.size());
  return 0;
}

}  // namespace fieldray::bench
