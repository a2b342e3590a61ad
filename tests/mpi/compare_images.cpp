// compare_images A.exr B.exr [TOLERANCE]: every channel of two images of one size, by name.
// Prints whether they are bit-identical, else the largest relative difference; exits 1 when
// it exceeds TOLERANCE (default 1e-6) or the images do not match in size or channels.
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace {

bool readImage(const std::string& path, OIIO::ImageSpec& spec, std::vector<float>& pixels) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) return false;
  spec = in->spec();
  pixels.resize(std::size_t(spec.width) * spec.height * spec.nchannels);
  return in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: compare_images A B [TOLERANCE]\n");
    return 2;
  }
  const double tolerance = argc > 3 ? std::stod(argv[3]) : 1e-6;
  OIIO::ImageSpec a, b;
  std::vector<float> pa, pb;
  if (!readImage(argv[1], a, pa) || !readImage(argv[2], b, pb)) {
    std::fprintf(stderr, "compare_images: cannot read the images\n");
    return 1;
  }
  if (a.width != b.width || a.height != b.height || a.nchannels != b.nchannels) {
    std::fprintf(stderr, "compare_images: sizes or channel counts differ\n");
    return 1;
  }
  double worst = 0;
  std::size_t differing = 0, values = 0;
  for (int ca = 0; ca < a.nchannels; ++ca) {
    const int cb = b.channelindex(a.channelnames[std::size_t(ca)]);
    if (cb < 0) {
      std::fprintf(stderr, "compare_images: no channel %s in B\n",
                   a.channelnames[std::size_t(ca)].c_str());
      return 1;
    }
    for (std::size_t i = 0; i < std::size_t(a.width) * a.height; ++i) {
      const double x = pa[i * a.nchannels + ca], y = pb[i * b.nchannels + cb];
      ++values;
      if (x == y) continue;
      ++differing;
      worst = std::max(worst, std::abs(x - y) / std::max(std::abs(x), std::abs(y)));
    }
  }
  if (differing == 0)
    std::printf("bit-identical: %zu values in %d channels\n", values, a.nchannels);
  else
    std::printf("%zu of %zu values differ; largest relative difference %.3g\n", differing, values,
                worst);
  return worst <= tolerance ? 0 : 1;
}
