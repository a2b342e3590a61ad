// Post-stack 3D SEG-Y through libsegyio (Debian libsegyio-dev), in the readers module
// (readers_module.h): inline- or crossline-sorted,
// every sample format segyio converts (IBM and IEEE float, integers). Index axes: i =
// crossline, j = inline, k = sample (time or depth); the spacing is the trace headers' bin
// size (CDP or source coordinates) and sample interval (ms or the depth unit) unless the scene
// gives one (1, 1, 1 when the headers hold no coordinates).
// Signed amplitudes map to density by `value`: "raw" (the amplitude), or "abs" (|amplitude|,
// so peaks and troughs both glow).
#include <fftw3.h>
#include <segyio/segy.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <optional>

#include "fieldray/io/volume/field_loaders.h"
#include "fieldray/util/error.h"
#include "readers_impl.h"

namespace fieldray::readers {
namespace {

struct SegyCloser {
  void operator()(segy_file* f) const { segy_close(f); }
};

/// Sample k of a trace in native byte order, as float.
float sampleAt(int format, const char* trace, int k) {
  auto as = [&](auto v) {
    std::memcpy(&v, trace + std::size_t(k) * sizeof v, sizeof v);
    return float(v);
  };
  switch (format) {
    case SEGY_IBM_FLOAT_4_BYTE:
    case SEGY_IEEE_FLOAT_4_BYTE:
      return as(float());
    case SEGY_SIGNED_INTEGER_4_BYTE:
      return as(std::int32_t());
    case SEGY_SIGNED_SHORT_2_BYTE:
      return as(std::int16_t());
    case SEGY_SIGNED_CHAR_1_BYTE:
      return as(std::int8_t());
    default:
      return NAN;
  }
}

bool supportedFormat(int format) {
  return format == SEGY_IBM_FLOAT_4_BYTE || format == SEGY_IEEE_FLOAT_4_BYTE ||
         format == SEGY_SIGNED_INTEGER_4_BYTE || format == SEGY_SIGNED_SHORT_2_BYTE ||
         format == SEGY_SIGNED_CHAR_1_BYTE;
}

/// The envelope of a trace: the magnitude of its analytic signal x + i·H[x] (H the Hilbert
/// transform), by FFT: keep the DC (and Nyquist) term, double the positive frequencies, drop
/// the negative ones, transform back. FFTW (Debian libfftw3) does the transforms; its plans
/// and buffers are owned here, made once per file.
class TraceEnvelope {
 public:
  explicit TraceEnvelope(int n)
      : n_(n),
        real_(fftw_alloc_real(std::size_t(n))),
        spectrum_(fftw_alloc_complex(std::size_t(n))),
        analytic_(fftw_alloc_complex(std::size_t(n))) {
    forward_ = fftw_plan_dft_r2c_1d(n, real_, spectrum_, FFTW_ESTIMATE);
    backward_ = fftw_plan_dft_1d(n, spectrum_, analytic_, FFTW_BACKWARD, FFTW_ESTIMATE);
  }
  ~TraceEnvelope() {
    fftw_destroy_plan(forward_);
    fftw_destroy_plan(backward_);
    fftw_free(real_);
    fftw_free(spectrum_);
    fftw_free(analytic_);
  }
  TraceEnvelope(const TraceEnvelope&) = delete;
  TraceEnvelope& operator=(const TraceEnvelope&) = delete;

  /// Replaces trace[0..n) by its envelope.
  void apply(float* trace, std::ptrdiff_t stride) {
    for (int k = 0; k < n_; ++k) real_[k] = trace[k * stride];
    fftw_execute(forward_);  // spectrum_[0 .. n/2]
    for (int k = 1; k < (n_ + 1) / 2; ++k) {
      spectrum_[k][0] *= 2;
      spectrum_[k][1] *= 2;
    }
    for (int k = n_ / 2 + 1; k < n_; ++k) spectrum_[k][0] = spectrum_[k][1] = 0;
    fftw_execute(backward_);
    for (int k = 0; k < n_; ++k)
      trace[k * stride] = float(std::hypot(analytic_[k][0], analytic_[k][1]) / n_);
  }

 private:
  int n_;
  double* real_;
  fftw_complex* spectrum_;
  fftw_complex* analytic_;
  fftw_plan forward_, backward_;
};

/// A post-stack cube's headers, read and checked (the file stays open for its traces).
struct SegyCube {
  std::unique_ptr<segy_file, SegyCloser> fp;
  char bin[SEGY_BINARY_HEADER_SIZE];
  int format = 0, samples = 0, bsize = 0, traces = 0, sorting = 0, inlines = 0, crosslines = 0;
  long trace0 = 0;
};

SegyCube openCube(const FieldDesc& desc) {
  const std::string path = desc.path + ".file";
  auto fail = [&](const std::string& why) { return InputError(desc.file, path, why); };
  SegyCube c;
  c.fp.reset(segy_open(desc.file.c_str(), "rb"));
  if (!c.fp) throw fail("cannot open file");
  segy_file* fp = c.fp.get();
  char* bin = c.bin;
  if (segy_binheader(fp, bin) != SEGY_OK) throw fail("cannot read the SEG-Y binary header");
  const int format = c.format = segy_format(bin), samples = c.samples = segy_samples(bin);
  const long trace0 = c.trace0 = segy_trace0(bin);
  const int bsize = c.bsize = segy_trsize(format, samples);
  if (samples < 2)
    throw fail("SEG-Y traces need at least 2 samples, the header says " + std::to_string(samples));
  if (bsize <= 0 || !supportedFormat(format))
    throw fail("unsupported SEG-Y sample format " + std::to_string(format));
  // segyio reads whole 4-byte words unless told the sample size (it would drop the last
  // sample of an odd-length int16 trace).
  if (segy_set_format(fp, format) != SEGY_OK)
    throw fail("unsupported SEG-Y sample format " + std::to_string(format));
  int& traces = c.traces;
  const int counted = segy_traces(fp, &traces, trace0, bsize);
  if (counted == SEGY_TRACE_SIZE_MISMATCH)
    throw fail("file size is not a whole number of traces (truncated?)");
  if (counted != SEGY_OK) throw fail("cannot count the SEG-Y traces");
  int& sorting = c.sorting;
  if (segy_sorting(fp, SEGY_TR_INLINE, SEGY_TR_CROSSLINE, SEGY_TR_OFFSET, &sorting, trace0,
                   bsize) != SEGY_OK ||
      (sorting != SEGY_INLINE_SORTING && sorting != SEGY_CROSSLINE_SORTING))
    throw fail("cannot tell the inline/crossline sorting: not a regular post-stack 3D cube");
  int offsets = 0;
  if (segy_offsets(fp, SEGY_TR_INLINE, SEGY_TR_CROSSLINE, traces, &offsets, trace0, bsize) !=
          SEGY_OK ||
      offsets != 1)
    throw fail("pre-stack SEG-Y (several offsets) is not a scalar volume");
  if (segy_lines_count(fp, SEGY_TR_INLINE, SEGY_TR_CROSSLINE, sorting, offsets, &c.inlines,
                       &c.crosslines, trace0, bsize) != SEGY_OK ||
      double(c.inlines) * c.crosslines != traces)
    throw fail("inline x crossline count does not match the " + std::to_string(traces) + " traces");
  if (c.inlines < 2 || c.crosslines < 2)
    throw fail("the cube needs at least 2 inlines and 2 crosslines");
  return c;
}

/// A trace's CDP position (bytes 181, 185), else its source position (73, 77), with the
/// coordinate scalar (71: a factor, or a divisor when negative) applied; false when the
/// header holds none.
bool tracePosition(const SegyCube& c, int trace, double& x, double& y) {
  char header[SEGY_TRACE_HEADER_SIZE];
  if (segy_traceheader(c.fp.get(), trace, header, c.trace0, c.bsize) != SEGY_OK) return false;
  std::int32_t scalar = 0, px = 0, py = 0;
  segy_get_field(header, SEGY_TR_SOURCE_GROUP_SCALAR, &scalar);
  const double scale = scalar > 0 ? scalar : scalar < 0 ? -1.0 / scalar : 1.0;
  for (const auto& [fx, fy] :
       {std::pair{SEGY_TR_CDP_X, SEGY_TR_CDP_Y}, std::pair{SEGY_TR_SOURCE_X, SEGY_TR_SOURCE_Y}}) {
    if (segy_get_field(header, fx, &px) != SEGY_OK || segy_get_field(header, fy, &py) != SEGY_OK)
      return false;
    if (px != 0 || py != 0) {
      x = px * scale;
      y = py * scale;
      return true;
    }
  }
  return false;
}

/// Which way the crossline and inline axes turn on the map, from the corner traces' positions:
/// +1 counter-clockwise (as east and north), −1 clockwise, 0 when the headers hold no positions.
int mapTurn(const SegyCube& c) {
  const bool byInline = c.sorting == SEGY_INLINE_SORTING;
  const int alongCrossline = byInline ? c.crosslines - 1 : (c.crosslines - 1) * c.inlines,
            alongInline = byInline ? (c.inlines - 1) * c.crosslines : c.inlines - 1;
  double x0, y0, x1, y1, x2, y2;
  if (!tracePosition(c, 0, x0, y0) || !tracePosition(c, alongCrossline, x1, y1) ||
      !tracePosition(c, alongInline, x2, y2))
    return 0;
  const double turn = (x1 - x0) * (y2 - y0) - (y1 - y0) * (x2 - x0);
  return turn > 0 ? 1 : turn < 0 ? -1 : 0;
}

/// The bins from the corner traces' positions (distance over line count, so a rotated survey
/// gives its true bin size) and the sample interval: crossline, inline, sample.
void readHeaderSpacing(const SegyCube& c, SegyGeometry& g) {
  float interval = 0;
  if (segy_sample_interval(c.fp.get(), 0.0f, &interval) == SEGY_OK) g.sampleInterval = interval;
  // Trace numbers of (inline 0, crossline 0), (0, last crossline) and (last inline, 0).
  const bool byInline = c.sorting == SEGY_INLINE_SORTING;
  const int origin = 0,
            alongCrossline = byInline ? c.crosslines - 1 : (c.crosslines - 1) * c.inlines,
            alongInline = byInline ? (c.inlines - 1) * c.crosslines : c.inlines - 1;
  double x0, y0, x1, y1, x2, y2;
  if (!tracePosition(c, origin, x0, y0) || !tracePosition(c, alongCrossline, x1, y1) ||
      !tracePosition(c, alongInline, x2, y2))
    return;
  const double crossline = std::hypot(x1 - x0, y1 - y0) / (c.crosslines - 1),
               inline_ = std::hypot(x2 - x0, y2 - y0) / (c.inlines - 1);
  const double vertical = g.sampleInterval / 1000;  // ms (time), or the depth unit
  if (!(crossline > 0 && inline_ > 0 && vertical > 0) || !std::isfinite(crossline + inline_))
    return;
  // Surveys have bins of metres to tens of metres and samples of 1–8 ms: a ratio beyond 1000
  // is a damaged or synthetic header, and would make the lattice step (a fraction of the
  // smallest spacing) so fine that a render never ends. The lattice keeps 1, 1, 1 then.
  const double largest = std::max({crossline, inline_, vertical}),
               smallest = std::min({crossline, inline_, vertical});
  if (!(largest <= 1000 * smallest)) return;
  g.binCrossline = crossline;
  g.binInline = inline_;
  g.headerSpacing = Vec3d(crossline, inline_, vertical);
}

}  // namespace

SegyGeometry readSegyGeometry(const FieldDesc& desc) {
  SegyCube c = openCube(desc);
  auto fail = [&](const std::string& why) {
    return InputError(desc.file, desc.path + ".file", why);
  };
  SegyGeometry g;
  g.samples = c.samples;
  g.format = c.format;
  g.inlineSorted = c.sorting == SEGY_INLINE_SORTING;
  std::vector<int> inlines(std::size_t(c.inlines)), crosslines(std::size_t(c.crosslines));
  if (segy_inline_indices(c.fp.get(), SEGY_TR_INLINE, c.sorting, c.inlines, c.crosslines, 1,
                          inlines.data(), c.trace0, c.bsize) != SEGY_OK ||
      segy_crossline_indices(c.fp.get(), SEGY_TR_CROSSLINE, c.sorting, c.inlines, c.crosslines, 1,
                             crosslines.data(), c.trace0, c.bsize) != SEGY_OK)
    throw fail("cannot read the inline and crossline numbers");
  g.inlines = {inlines.front(), inlines.back(), c.inlines};
  g.crosslines = {crosslines.front(), crosslines.back(), c.crosslines};
  readHeaderSpacing(c, g);
  std::int32_t measurement = 0;
  if (segy_get_bfield(c.bin, SEGY_BIN_MEASUREMENT_SYSTEM, &measurement) == SEGY_OK)
    g.measurement = measurement;
  return g;
}

GridField loadSegy(const FieldDesc& desc, const LatticeWindowFn& window) {
  const std::string path = desc.path + ".file";
  auto fail = [&](const std::string& why) { return InputError(desc.file, path, why); };
  SegyCube cube = openCube(desc);
  segy_file* const fpRaw = cube.fp.get();
  // The headers' bins and sample interval unless the scene gives field.spacing.
  Vec3d spacing = desc.spacing;
  if (!desc.spacingGiven) {
    SegyGeometry g;
    readHeaderSpacing(cube, g);
    if (g.headerSpacing) spacing = *g.headerSpacing;
  }
  // k is time or depth, drawn downwards. When the crossline and inline axes turn as east and
  // north do, (crossline, inline, down) is a left-handed frame, which any view of a
  // right-handed world shows mirrored: k then runs along −z, and the world is (crossline,
  // inline, elevation), z up. Turning the other way, (crossline, inline, down) is
  // right-handed as it stands.
  const bool elevation = mapTurn(cube) > 0;
  Vec3d steps = spacing;
  if (elevation) steps[2] = -steps[2];
  const Affine worldFromIndex = Affine::scaleTranslate(steps, desc.origin);
  const int format = cube.format, samples = cube.samples, bsize = cube.bsize, traces = cube.traces,
            sorting = cube.sorting, inlines = cube.inlines, crosslines = cube.crosslines;
  const long trace0 = cube.trace0;
  checkGridSamples(double(inlines) * crosslines * samples, desc.file, path);

  // The window: a range of crosslines, inlines or samples (all of them without one).
  const int full[3] = {crosslines, inlines, samples};
  int lo[3] = {0, 0, 0}, n[3] = {crosslines, inlines, samples};
  if (window)
    if (const auto w = window(worldFromIndex, full)) {
      lo[w->axis] = std::clamp(w->lo, 0, full[w->axis] - 1);
      n[w->axis] = std::clamp(w->hi, lo[w->axis], full[w->axis] - 1) - lo[w->axis] + 1;
    }
  GridField field;
  field.samples = DenseSamples(n[0], n[1], n[2]);
  std::vector<char> raw(static_cast<std::size_t>(bsize));
  std::vector<float> trace(static_cast<std::size_t>(samples));
  std::optional<TraceEnvelope> envelope;
  if (desc.value == FieldDesc::Value::Envelope) envelope.emplace(samples);
  for (int t = 0; t < traces; ++t) {
    const int il = sorting == SEGY_INLINE_SORTING ? t / crosslines : t % inlines;
    const int xl = sorting == SEGY_INLINE_SORTING ? t % crosslines : t / inlines;
    if (xl < lo[0] || xl >= lo[0] + n[0] || il < lo[1] || il >= lo[1] + n[1]) continue;  // unread
    if (segy_readtrace(fpRaw, t, raw.data(), trace0, bsize) != SEGY_OK)
      throw fail("cannot read trace " + std::to_string(t));
    segy_to_native(format, samples, raw.data());  // byte order (and IBM → IEEE), not the type
    for (int k = 0; k < samples; ++k) trace[std::size_t(k)] = sampleAt(format, raw.data(), k);
    if (envelope) envelope->apply(trace.data(), 1);  // of the whole trace, then windowed
    for (int k = 0; k < n[2]; ++k)
      field.samples.at(xl - lo[0], il - lo[1], k) = trace[std::size_t(k + lo[2])];
  }
  field.info.name = envelope ? "amplitude envelope" : "amplitude";
  normalizeGridSamples(field, desc);  // |amplitude| for abs
  // A window of the whole cube: its map, extent and sample positions are the whole one's.
  field.samples.setFirstIndex({lo[0], lo[1], lo[2]});
  field.extentMax = Vec3d(crosslines - 1, inlines - 1, samples - 1);
  field.worldFromIndex = worldFromIndex;
  field.info.frame = elevation ? WorldFrame::ZUp : WorldFrame::DepthDown;
  return field;
}

}  // namespace fieldray::readers
