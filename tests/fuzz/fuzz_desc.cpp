// The C++ API's door: a SceneDesc edited after parse() and given to Session::render, which
// must check it as the parser checks a scene (scene/scene_check.h). The input's bytes pick
// which members to overwrite and with what (any double, NaN and ±inf included), over a scene
// of the analytic field. Anything but an InputError or an image is a finding. A description
// that passes the check is rendered small and at a bounded step, so that the fuzzer explores
// the checks rather than long renders.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>

#include "fieldray/scene/scene_check.h"
#include "fieldray/session/session.h"
#include "fuzz_support.h"

namespace {

using namespace fieldray;

/// The input as a stream of choices; past its end every read gives 0.
class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  bool more() const { return at_ < size_; }
  std::uint8_t byte() { return at_ < size_ ? data_[at_++] : 0; }
  /// A double: half the time any 64 bits (NaN, ±inf, denormals), else a small round value.
  double number() {
    if (byte() & 1) {
      std::uint64_t bits = 0;
      for (int b = 0; b < 8; ++b) bits = bits << 8 | byte();
      double v;
      std::memcpy(&v, &bits, sizeof v);
      return v;
    }
    return (int(byte()) - 128) / 16.0;
  }
  Vec3d vec() {
    const double x = number(), y = number();
    return Vec3d(x, y, number());
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_, at_ = 0;
};

/// A pixel count from a fuzzed double: a cast of NaN or of a value beyond int is undefined.
int pixels(double v) { return std::isfinite(v) ? int(std::clamp(v * 64, -1e6, 1e6)) : 0; }

struct Base {
  std::unique_ptr<Session> session;
  SceneDesc desc;
};

Base& base() {
  static Base b = [] {
    Base made;
    made.session = Session::fromJson(nlohmann::json::parse(R"({
          "field": {"type": "charges", "charges": [{"position": [0.2, 0, 0], "charge": 1},
                                                   {"position": [-0.2, 0, 0], "charge": -1}],
                    "box": [[-1, -1, -1], [1, 1, 1]]},
          "image": {"width": 6, "height": 5}, "model": {"tau": 2, "step": 0.5}})"),
                                     "fuzz.json");
    made.desc = made.session->parse(made.session->scene());
    return made;
  }();
  return b;
}

void mutate(SceneDesc& d, Bytes& in) {
  ChannelDesc* channels[] = {&d.color.hue, &d.color.saturation, &d.color.value};
  while (in.more()) {
    switch (in.byte() % 24) {
      case 0:
        d.image.width = pixels(in.number());
        break;
      case 1:
        d.image.height = pixels(in.number());
        break;
      case 2:
        d.camera.given = !d.camera.given;
        break;
      case 3:
        d.camera.eye = in.vec();
        break;
      case 4:
        d.camera.target = in.vec();
        break;
      case 5:
        d.camera.up = in.vec();
        break;
      case 6:
        d.camera.fovDegrees = in.number();
        break;
      case 7:
        d.camera.zoom = in.number();
        break;
      case 8:
        d.camera.projection = in.byte() & 1 ? Projection::Orthographic : Projection::Perspective;
        d.camera.height = in.number();
        break;
      case 9:
        d.camera.boxGiven = true;
        d.camera.boxLo = in.vec(), d.camera.boxHi = in.vec();
        break;
      case 10:
        d.model.tau = in.number();
        break;
      case 11:
        d.model.gamma = in.number();
        break;
      case 12:
        d.model.step = in.number();
        break;
      case 13:
        d.lights.push_back({in.vec(), in.number()});
        break;
      case 14:
        d.clips.push_back({in.vec(), in.vec(), in.byte() & 1 ? Space::Data : Space::Fitted});
        break;
      case 15:
        d.mode = Mode(in.byte() % 4);
        break;
      case 16:
        d.threshold.window = in.byte() & 1;
        d.threshold.value = in.number(), d.threshold.lo = in.number(), d.threshold.hi = in.number();
        break;
      case 17: {
        SlicePlane p;
        p.axis = int(in.byte() % 4) - 1;
        p.at = in.number(), p.point = in.vec(), p.normal = in.vec();
        d.slices.planes.push_back(p);
        d.slices.opacity = in.number();
        break;
      }
      case 18:
        d.field.range = ValueRange{in.number(), in.number()};
        break;
      case 19:
        d.field.transfer.push_back({in.number(), in.number()});
        break;
      case 20: {
        ChannelDesc& ch = *channels[in.byte() % 3];
        ch.rangeMode = ChannelDesc::RangeMode(in.byte() % 3);
        ch.range = {in.number(), in.number()};
        ch.logScale = in.byte() & 1;
        break;
      }
      case 21: {
        ChannelDesc& ch = *channels[in.byte() % 3];
        ch.exponent = in.number();
        ch.to = {in.number(), in.number()};
        break;
      }
      case 22:
        channels[in.byte() % 3]->constant = in.number();
        break;
      case 23:
        d.model.ambient = in.number(), d.threshold.ambient = in.number();
        break;
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Base& b = base();
  SceneDesc d = b.desc;
  Bytes in(data, size);
  mutate(d, in);
  try {
    checkSceneDesc(d);
    // Valid: rendered, but small and at a bounded step (a 4096² image at step 1e-4 is valid
    // and takes hours, which is no finding).
    d.image.width = std::min(d.image.width, 8), d.image.height = std::min(d.image.height, 8);
    d.model.step = std::max(d.model.step, 0.05);
    d.lights.resize(std::min<std::size_t>(d.lights.size(), 4));
    const Rendering r = b.session->render(d);
    // Never a NaN image: every colour and channel value of an accepted description is finite.
    for (float v : r.image.rgb)
      if (!std::isfinite(v)) std::abort();
    for (const auto& channel : r.image.channels)
      for (float v : channel.second)
        if (!std::isfinite(v)) std::abort();
  } catch (const InputError& e) {
    if (std::getenv("FIELDRAY_FUZZ_VERBOSE")) std::fprintf(stderr, "%s\n", e.what());
  }
  return 0;
}
