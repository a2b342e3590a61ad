// fieldray-mpi: one frame of a field split across MPI ranks (docs/design.md §12). Every rank
// parses the scene, loads its data, computes the same decomposition and traces its slab's parts
// of every ray; rank 0 gathers the parts (direct send), composites them front to back by entry
// and writes the image, which equals `fieldray render`'s. A separate executable, so the
// ordinary binary never starts MPI. Errors: every stage ends in an agreement, so a failing rank
// makes every rank stop; rank 0 prints the first message, one line, and all exit non-zero.
#include <mpi.h>
#include <sys/resource.h>
#include <tbb/global_control.h>

#include <CLI/CLI.hpp>
#include <array>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <new>
#include <string>
#include <type_traits>
#include <vector>

#include "../cli/render_options.h"
#include "fieldray/io/image/image_io.h"
#include "fieldray/io/volume/field_loaders.h"
#include "fieldray/scene/animation.h"
#include "fieldray/scene/decomposition.h"
#include "fieldray/scene/json_reader.h"
#include "fieldray/scene/scene_parse.h"
#include "fieldray/scene/view.h"
#include "fieldray/session/animation_look.h"
#include "fieldray/session/session.h"
#include "fieldray/trace/render.h"
#include "fieldray/util/error.h"
#include "fieldray/util/memory_budget.h"
#include "stages.h"
#include "whole_field.h"

namespace fieldray::mpi {
namespace {

using Clock = std::chrono::steady_clock;
double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

/// FNV-1a, 64 bits: a hash that is the same on every rank and build.
std::uint64_t fnv1a(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  return h;
}

std::uint64_t allReduce(std::uint64_t value, MPI_Op op) {
  std::uint64_t out = 0;
  MPI_Allreduce(&value, &out, 1, MPI_UINT64_T, op, MPI_COMM_WORLD);
  return out;
}

/// The command line of `fieldray render`, as cli/render_options.h gives it to both.
using Options = cli::CommonRenderOptions;

/// Peak resident memory of this process, MiB.
double peakMiB() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_maxrss) / 1024.0;
}

/// One RayPartial (or AttributePartial) as MPI sees it: its bytes (every rank runs this binary
/// on one kind of host).
template <class Part>
class PartType {
 public:
  PartType() {
    static_assert(std::is_trivially_copyable_v<Part>);
    MPI_Type_contiguous(int(sizeof(Part)), MPI_BYTE, &type_);
    MPI_Type_commit(&type_);
  }
  ~PartType() { MPI_Type_free(&type_); }
  PartType(const PartType&) = delete;
  PartType& operator=(const PartType&) = delete;
  MPI_Datatype get() const { return type_; }

 private:
  MPI_Datatype type_;
};

/// The framing looks' opacity (OpacityFn, scene/view.h) for ranks that each hold a slab of the
/// data: every rank traces its part of a look, rank 0 composites each pixel as it does the
/// image's, and every rank gets the result, so every rank frames as the single process does.
OpacityFn distributedOpacity(const MpiSession& mpi, const SceneData& data, const OwnedSlab& slab) {
  return [&mpi, &data, slab](const View& look) {
    if (look.mode == Mode::Threshold) {  // hit anywhere: a rank's own crossing, or-ed
      const RenderedImage hits = renderNearestHitSlab(data, look, slab);
      std::vector<float> A;
      for (const auto& [name, values] : hits.channels)
        if (name == "A") A = values;
      MPI_Allreduce(MPI_IN_PLACE, A.data(), int(A.size()), MPI_FLOAT, MPI_MAX, MPI_COMM_WORLD);
      return A;
    }
    const PartType<RayPartial> partType;
    std::vector<RayPartial> mine = renderPartials(data, look, slab);
    const std::size_t pixels = mine.size();
    std::vector<RayPartial> all(mpi.rank() == 0 ? pixels * std::size_t(mpi.size()) : 0);
    MPI_Gather(mine.data(), int(pixels), partType.get(), all.data(), int(pixels), partType.get(), 0,
               MPI_COMM_WORLD);
    std::vector<float> A(pixels);
    if (mpi.rank() == 0) {
      std::vector<RayPartial> ray(std::size_t(mpi.size()));
      for (std::size_t i = 0; i < pixels; ++i) {
        for (int r = 0; r < mpi.size(); ++r) ray[std::size_t(r)] = all[std::size_t(r) * pixels + i];
        const RayPartial whole = compositeByEntry(ray.data(), mpi.size(), look.model.tau);
        A[i] = float(finishPartial(whole, look.model.tau, look.phase.enabled()).A);
      }
    }
    MPI_Bcast(A.data(), int(pixels), MPI_FLOAT, 0, MPI_COMM_WORLD);
    return A;
  };
}

/// Threshold and slice modes: every rank's own hit per pixel (the first owned crossing; a plane
/// point in its slab); rank 0 keeps the nearest hit (its colour and channels) per pixel.
int renderNearestHitFrame(const MpiSession& mpi, Stages& stages,
                          const std::shared_ptr<const SceneData>& data, const View& view,
                          const Decomposition& decomposition,
                          const std::vector<std::string>& outputs, const Options& options) {
  RenderedImage image;
  int status = stages.run(
      [&] { image = renderNearestHitSlab(*data, view, decomposition.slab(mpi.rank())); });
  if (status) return status;
  // Per pixel: R, G, B, then the channels (Z, A, N.x, N.y, N.z).
  const std::size_t pixels = std::size_t(image.width) * image.height;
  const std::size_t values = 3 + image.channels.size();
  std::vector<float> mine(pixels * values);
  for (std::size_t i = 0; i < pixels; ++i) {
    for (int c = 0; c < 3; ++c) mine[i * values + c] = image.rgb[3 * i + c];
    for (std::size_t c = 0; c < image.channels.size(); ++c)
      mine[i * values + 3 + c] = image.channels[c].second[i];
  }
  std::vector<float> all;
  status = stages.run([&] {
    if (mpi.rank() == 0) all.resize(mine.size() * std::size_t(mpi.size()));
  });
  if (status) return status;
  MPI_Gather(mine.data(), int(mine.size()), MPI_FLOAT, all.data(), int(mine.size()), MPI_FLOAT, 0,
             MPI_COMM_WORLD);
  status = stages.run([&] {
    if (mpi.rank() != 0) return;
    std::size_t z = 0, a = 0;
    for (std::size_t c = 0; c < image.channels.size(); ++c) {
      if (image.channels[c].first == "Z") z = 3 + c;
      if (image.channels[c].first == "A") a = 3 + c;
    }
    for (std::size_t i = 0; i < pixels; ++i) {
      int best = 0;  // no hit anywhere: rank 0's background pixel
      float nearest = HUGE_VALF;
      for (int r = 0; r < mpi.size(); ++r) {
        const float* p = &all[(std::size_t(r) * pixels + i) * values];
        if (p[a] > 0 && p[z] < nearest) nearest = p[z], best = r;
      }
      const float* p = &all[(std::size_t(best) * pixels + i) * values];
      for (int c = 0; c < 3; ++c) image.rgb[3 * i + c] = p[c];
      for (std::size_t c = 0; c < image.channels.size(); ++c)
        image.channels[c].second[i] = p[3 + c];
    }
    writeRendered(image, outputs);
  });
  if (status) return status;
  if (mpi.rank() == 0 && !options.quiet)
    for (const std::string& out : outputs)
      std::fprintf(stderr, "fieldray: wrote %s\n", out.c_str());
  return 0;
}

/// The slabs this rank's data was split into (kept while frames share the session's load).
struct Loaded {
  Decomposition decomposition;
};

/// Renders one frame split across the ranks and writes it to `outputs` (rank 0). With `sample`
/// (an animation look's small frame): nothing is written or reported; every rank gets the view,
/// and rank 0 the emitter's image (a surface mode's look needs only the view's box).
int renderFrame(const MpiSession& mpi, Stages& stages, Session& session, const SceneDesc& desc,
                const std::vector<std::string>& outputs, const Options& options, Loaded& loaded,
                Rendering* sample = nullptr) {
  const auto t0 = Clock::now();
  View view;
  std::shared_ptr<const SceneData> data;
  Decomposition& decomposition = loaded.decomposition;
  std::vector<std::string> warnings;  // rank 0 prints them, as `fieldray render` would
  int status = stages.run([&] {
    if (desc.mode == Mode::Slice && desc.slices.emitter)
      throw InputError(desc.file, "slices.emitter",
                       "fieldray-mpi does not composite slices over the emitter (render it with "
                       "fieldray render, or without \"emitter\")");
    // The session's cache keeps the slab while the data keys stay; a new load reads only it.
    data = session.data(desc, &warnings, nullptr, [&](const SceneDesc&) {
      std::shared_ptr<const SceneData> part;
      // Attributes are read whole on every rank (a rank samples them only in its slab).
      auto attributes = [&] {
        std::vector<Field> fields;
        for (const AttributeDesc& a : desc.attributes) fields.push_back(loadField(a.field));
        return fields;
      };
      // A raw field (or uncompressed, axis-aligned MetaImage, whose samples are raw after a
      // header) reads only its slab's byte range; anything else is read whole.
      SceneDesc samples = desc;
      if (desc.field.type == FieldDesc::Type::Mhd) {
        const MhdData mhd = readMhdHeader(desc.field);
        if (!mhd.compressed && mhd.axisAligned) samples.field = mhd.raw;
      }
      if (const auto planes = decomposeRawField(samples, mpi.size())) {
        // A named pair, not a structured binding: clang 14 cannot capture bindings in a lambda.
        const auto slices = rawSlabSlices(samples, *planes, mpi.rank());
        part = buildSceneData(
            desc,
            Field(loadSlab(stages, samples.field,
                           [&](const FieldDesc& d) {
                             return loadRawFieldSlices(d, slices.first, slices.second);
                           })),
            attributes());
        decomposition = *planes;
      } else if (const auto topology =
                     desc.field.type == FieldDesc::Type::Vdb && !desc.field.denseVdb
                         ? readVdbTopology(desc.field)
                         : std::nullopt) {
        // A sparse VDB: planes from its topology, then a clipped read of the slab and ghost.
        decomposition = decomposeSparseVdb(desc, *topology, mpi.size());
        const VdbClip clip = vdbSlabClip(desc, *topology, decomposition, mpi.rank());
        part = buildSceneData(
            desc,
            Field(loadSlab(stages, desc.field,
                           [&](const FieldDesc& d) { return loadSparseVdbField(d, &clip); })),
            attributes());
      } else if (desc.field.type == FieldDesc::Type::Segy) {
        // SEG-Y: the headers give the cube; only the slab's traces (or samples) are read.
        std::optional<LatticeSlab> slab;
        GridField grid = loadSlab(stages, desc.field, [&](const FieldDesc& d) {
          return loadSegyField(
              d,
              [&](const Affine& worldFromIndex, const int dims[3]) -> std::optional<LatticeWindow> {
                slab = latticeSlab(desc, worldFromIndex, dims, Vec3d(0, 0, 0),
                                   Vec3d(dims[0] - 1, dims[1] - 1, dims[2] - 1), mpi.size(),
                                   mpi.rank());
                if (!slab) return std::nullopt;
                return LatticeWindow{slab->decomposition.axis, slab->k0, slab->k1};
              });
        });
        part = buildSceneData(desc, Field(std::move(grid)), attributes());
        decomposition = slab ? slab->decomposition : decompose(*part, mpi.size());
      } else {
        // Read whole; a dense grid is then cropped to the slab (the rest is freed).
        Field field = loadField(desc.field);
        const auto cropped = cropDenseGrid(desc, field, mpi.size(), mpi.rank());
        part = buildSceneData(desc, std::move(field), attributes());
        decomposition = cropped ? *cropped : decompose(*part, mpi.size());
      }
      return part;
    });
  });
  if (status) return status;
  // The default normalisation is the whole data's range; a rank may hold only its slab.
  SceneDesc viewDesc = desc;
  if (!viewDesc.field.range && viewDesc.field.transfer.empty()) {
    const ValueRange local = data->valueRange();
    double range[2] = {local.lo, -local.hi}, global[2];  // min of lo and of −hi: one reduction
    MPI_Allreduce(range, global, 2, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
    viewDesc.field.range = ValueRange{global[0], -global[1]};
  }
  status = stages.run([&] {
    view =
        makeView(*data, viewDesc, distributedOpacity(mpi, *data, decomposition.slab(mpi.rank())));
    warnings.insert(warnings.end(), view.warnings.begin(), view.warnings.end());
    if (mpi.rank() == 0 && !sample)
      for (const std::string& w : warnings)
        std::fprintf(stderr, "fieldray: warning: %s\n", w.c_str());
    // Rank 0 gathers every rank's part of every pixel: refuse what it cannot hold before any
    // rank traces (a surface mode sends R, G, B and five channels a pixel).
    const bool surfaces = view.mode == Mode::Threshold || view.mode == Mode::Slice;
    const double perPixel =
        surfaces ? 8 * sizeof(float)
                 : sizeof(RayPartial) + data->attributes.size() * sizeof(AttributePartial);
    if (mpi.rank() == 0)
      checkMemoryBudget(
          double(view.image.width) * view.image.height * mpi.size() * perPixel,
          "rank 0's gather buffer (pixels × ranks × " + std::to_string(int(perPixel)) + " bytes)",
          desc.file, "image");
  });
  if (status) return status;
  const auto t1 = Clock::now();
  if (sample) sample->view = view;
  if (view.mode == Mode::Threshold || view.mode == Mode::Slice) {
    if (sample) return 0;
    return renderNearestHitFrame(mpi, stages, data, view, decomposition, outputs, options);
  }
  std::vector<RayPartial> parts;
  std::vector<AttributePartial> attributeParts;
  const int attributeCount = int(data->attributes.size());
  status = stages.run([&] {
    parts = renderPartials(*data, view, decomposition.slab(mpi.rank()), nullptr,
                           attributeCount ? &attributeParts : nullptr);
  });
  if (status) return status;  // (the agreement is also the barrier: the gather times the exchange)
  const auto t2 = Clock::now();

  // Direct send: every rank's parts to rank 0, which composites each pixel by entry.
  const std::size_t pixels = parts.size();
  const PartType<RayPartial> partType;
  const PartType<AttributePartial> attributePartType;
  // Uninitialised storage (the gather writes every byte): no pass over 56 bytes a pixel a rank.
  struct RawDelete {
    void operator()(RayPartial* p) const { ::operator delete[](p); }
  };
  std::unique_ptr<RayPartial[], RawDelete> all;
  std::vector<AttributePartial> allAttributes;
  status = stages.run([&] {
    if (mpi.rank() == 0) {
      all.reset(
          static_cast<RayPartial*>(::operator new[](sizeof(RayPartial) * pixels * mpi.size())));
      allAttributes.resize(attributeParts.size() * std::size_t(mpi.size()));
    }
  });
  if (status) return status;
  MPI_Gather(parts.data(), int(pixels), partType.get(), all.get(), int(pixels), partType.get(), 0,
             MPI_COMM_WORLD);
  if (attributeCount)
    MPI_Gather(attributeParts.data(), int(attributeParts.size()), attributePartType.get(),
               allAttributes.data(), int(attributeParts.size()), attributePartType.get(), 0,
               MPI_COMM_WORLD);
  const auto t3 = Clock::now();
  double composite = 0;
  status = stages.run([&] {
    if (mpi.rank() != 0) return;
    std::vector<RayPartial> ray(std::size_t(mpi.size()));
    std::vector<AttributePartial> rayAttributes(std::size_t(mpi.size()) * attributeCount);
    const std::size_t rankStride = pixels * std::size_t(attributeCount);
    for (std::size_t i = 0; i < pixels; ++i) {
      for (int r = 0; r < mpi.size(); ++r) {
        ray[std::size_t(r)] = all[std::size_t(r) * pixels + i];
        for (int k = 0; k < attributeCount; ++k)
          rayAttributes[std::size_t(r) * attributeCount + k] =
              allAttributes[std::size_t(r) * rankStride + i * attributeCount + k];
      }
      parts[i] = compositeByEntry(ray.data(), rayAttributes.data(), mpi.size(), attributeCount,
                                  view.model.tau, attributeParts.data() + i * attributeCount);
    }
    composite = seconds(Clock::now() - t3);
    RenderedImage image = developPartials(*data, view, parts, attributeParts);
    if (sample) {
      sample->image = std::move(image);
      return;
    }
    if (const std::string empty = emptyImageWarning(desc, image); !empty.empty())
      std::fprintf(stderr, "fieldray: warning: %s\n", empty.c_str());
    for (const std::string& w : image.warnings)
      std::fprintf(stderr, "fieldray: warning: %s: %s\n", desc.file.c_str(), w.c_str());
    writeRendered(image, outputs);
  });
  if (status || sample) return status;
  if (options.stats) {
    double local[3] = {seconds(t1 - t0), seconds(t2 - t1), peakMiB()}, worst[3] = {0, 0, 0};
    MPI_Reduce(local, worst, 3, MPI_DOUBLE, MPI_MAX, 0, MPI_COMM_WORLD);
    std::vector<double> memory(std::size_t(mpi.size()));
    MPI_Gather(&local[2], 1, MPI_DOUBLE, memory.data(), 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
    if (mpi.rank() == 0) {
      std::fprintf(stderr,
                   "fieldray: %d ranks: load %.3f s, trace %.3f s (slowest rank), gather %.3f s, "
                   "composite %.3f s; peak memory per rank (MiB):",
                   mpi.size(), worst[0], worst[1], seconds(t3 - t2), composite);
      for (double m : memory) std::fprintf(stderr, " %.0f", m);
      std::fprintf(stderr, "\n");
    }
  }
  if (mpi.rank() == 0 && !options.quiet)
    for (const std::string& out : outputs)
      std::fprintf(stderr, "fieldray: wrote %s\n", out.c_str());
  return 0;
}

int run(const MpiSession& mpi, Stages& stages, const Options& options) {
  nlohmann::json json;
  SceneDesc desc;
  std::unique_ptr<Session> session;  // a scene file or a bare data file, as the CLI opens them
  std::vector<std::string> outputs = options.outputs;
  int status = stages.run([&] {
    session = Session::open(options.scene);
    json = session->withOverrides({}, options.overrides, options.shorthands);
    desc = session->parse(json);
    if (outputs.empty() && !desc.output.empty()) outputs.push_back(desc.output);
    if (outputs.empty())
      throw InputError(options.scene, "output", "no output: give -o FILE or \"output\"");
    if (mpi.rank() == 0)
      for (const std::string& out : outputs) checkOutputPath(out);
  });
  if (status) return status;
  // Ranks started with different arguments, or reading scene files that differ (node-local
  // copies), would hang in a collective or composite a wrong image: agree first.
  status = stages.run([&] {
    const std::uint64_t mine = fnv1a(json.dump()), low = allReduce(mine, MPI_MIN),
                        high = allReduce(mine, MPI_MAX);
    if (low != high)
      throw InputError(options.scene, "",
                       "the ranks parsed different scenes (started with different arguments, or "
                       "reading scene files that differ): every rank must see the same scene");
  });
  if (status) return status;
  Loaded loaded;  // reused by frames while the data keys stay
  if (desc.animation.frames == 0)
    return renderFrame(mpi, stages, *session, desc, outputs, options, loaded);
  // The framing and the colour ranges hold still over the whole animation, resolved as
  // `fieldray render` resolves them (animation_look.h), each sampled frame split across the
  // ranks; rank 0 pools the colour and gives every rank the block.
  AnimationLook look;
  struct LookStopped {};  // a sampled frame failed on every rank (stages agree), reported
  status = 0;
  try {
    status = stages.run([&] {
      look = resolveAnimationLook(
          [&](const SceneDesc& frame) {
            Rendering r;
            if (int failed = renderFrame(mpi, stages, *session, frame, {}, options, loaded, &r)) {
              status = failed;
              throw LookStopped{};
            }
            return r;
          },
          json, desc);
      std::string colour = look.color ? colorToJson(*look.color).dump() : "";
      int length = int(colour.size());
      MPI_Bcast(&length, 1, MPI_INT, 0, MPI_COMM_WORLD);
      colour.resize(std::size_t(length));
      MPI_Bcast(colour.data(), length, MPI_CHAR, 0, MPI_COMM_WORLD);
      if (length)
        look.color = parseColor(JsonNode(nlohmann::json::parse(colour), "color", desc.file));
    });
  } catch (const LookStopped&) {
  }
  if (status) return status;
  for (int k = 0; k < desc.animation.frames; ++k) {
    SceneDesc frame;
    status = stages.run([&] { frame = applyAnimationLook(look, frameScene(json, desc, k)); });
    if (status) return status;
    std::vector<std::string> named;
    for (const std::string& out : outputs)
      named.push_back(frameFileName(out, k, desc.animation.frames));
    if ((status = renderFrame(mpi, stages, *session, frame, named, options, loaded))) return status;
  }
  return 0;
}

}  // namespace
}  // namespace fieldray::mpi

int main(int argc, char** argv) {
  using namespace fieldray;
  mpi::MpiSession session(argc, argv);
  CLI::App app{"fieldray-mpi: one frame of a field split across MPI ranks", "fieldray-mpi"};
  app.require_subcommand(1);
  mpi::Options options;
  auto* render = app.add_subcommand(
      "render", "render a scene (emitter, x-ray, threshold or slices) split across the ranks");
  cli::addRenderOptions(*render, options, " per rank");  // as `fieldray render` takes them
  // Every rank parses, then all agree before anything else: a rank whose command line fails
  // (an MPMD launch, a typo in one app context) must not leave the others waiting.
  mpi::Stages stages(session);
  int help = 0;  // --help (or --version) on this rank
  std::string helpText;
  const int parsed = stages.run([&] {
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      if (e.get_exit_code() != 0)
        throw InputError("", "", std::string(e.what()) + " (see fieldray-mpi --help)");
      help = 1;
      helpText = app.help();
    }
  });
  if (parsed) return parsed;
  int helpEverywhere = 0, helpSomewhere = 0;
  MPI_Allreduce(&help, &helpEverywhere, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  MPI_Allreduce(&help, &helpSomewhere, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  if (helpSomewhere) {
    if (session.rank() != 0) return helpEverywhere ? 0 : 2;
    if (helpEverywhere) {
      std::fputs(helpText.c_str(), stdout);
      return 0;
    }
    std::fprintf(stderr,
                 "fieldray: error: --help on some ranks only: the ranks were started with "
                 "different command lines\n");
    return 2;
  }
  std::unique_ptr<tbb::global_control> parallelism;
  if (options.threads > 0)
    parallelism = std::make_unique<tbb::global_control>(
        tbb::global_control::max_allowed_parallelism, options.threads);
  return mpi::run(session, stages, options);
}
