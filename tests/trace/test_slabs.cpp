// A frame rendered as slabs in one process (docs/design.md §12): each slab owner's parts of
// every ray, composited by entry, equal the single render on every channel, for a dense grid,
// a tet mesh and a sparse VDB, with a clip plane and a bounding mesh, for 2 and 3 slabs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "fem_util.h"
#include "fieldray/io/volume/field_loaders.h"
#include "fieldray/scene/decomposition.h"
#include "fieldray/scene/scene_parse.h"
#include "fieldray/scene/view.h"
#include "fieldray/trace/render.h"
#include "mesh_util.h"
#include "test_util.h"

namespace fieldray {
namespace {

using json = nlohmann::json;
using test::TempDir;

/// Renders `scene` whole and as `ranks` slabs; returns the largest relative difference over
/// every channel and pixel, and how many values differ at all.
std::pair<double, std::size_t> slabDifference(const json& scene, const std::string& file,
                                              int ranks) {
  const SceneDesc desc = parseScene(scene, file);
  const auto data = loadSceneData(desc);
  const View view = makeView(*data, desc);
  const RenderedImage whole = renderImage(*data, view);
  const Decomposition d = decompose(*data, ranks);
  std::vector<std::vector<RayPartial>> parts;
  const int count = int(data->attributes.size());
  std::vector<std::vector<AttributePartial>> attributeParts{std::size_t(ranks)};
  for (int r = 0; r < ranks; ++r) {
    parts.push_back(renderPartials(*data, view, d.slab(r), nullptr, &attributeParts[r]));
    std::size_t owned = 0;
    for (const RayPartial& p : parts.back()) owned += !p.empty() && p.Lambda > 0;
    EXPECT_GT(owned, 20u) << "slab " << r << " of " << ranks << " sees density: a real split";
  }
  std::vector<RayPartial> composite(parts[0].size());
  std::vector<AttributePartial> attributeComposite(composite.size() * count);
  for (std::size_t i = 0; i < composite.size(); ++i) {
    std::vector<RayPartial> ray;
    std::vector<AttributePartial> rayAttributes;
    for (int r = 0; r < ranks; ++r) {
      ray.push_back(parts[std::size_t(r)][i]);
      for (int k = 0; k < count; ++k) rayAttributes.push_back(attributeParts[r][i * count + k]);
    }
    composite[i] = compositeByEntry(ray.data(), rayAttributes.data(), ranks, count, view.model.tau,
                                    attributeComposite.data() + i * count);
    EXPECT_EQ(composite[i].M, compositeByEntry(ray.data(), ranks, view.model.tau).M);
  }
  const RenderedImage split = developPartials(*data, view, composite, attributeComposite);
  EXPECT_EQ(whole.channels.size(), split.channels.size());
  EXPECT_EQ(whole.channels.size(), 5u + 2u * count);
  double worst = 0;
  std::size_t differing = 0, covered = 0;
  for (std::size_t c = 0; c < whole.channels.size(); ++c) {
    const auto& a = whole.channels[c].second;
    const auto& b = split.channels[c].second;
    EXPECT_EQ(whole.channels[c].first, split.channels[c].first);
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (a[i] != b[i]) ++differing;
      if (a[i] != 0) ++covered;
      worst = std::max(
          worst, std::abs(double(a[i]) - b[i]) /
                     std::max(1e-30, std::max(std::abs(double(a[i])), std::abs(double(b[i])))));
    }
  }
  EXPECT_GT(covered, 50u) << "the image sees the field";
  std::printf("[ slabs    ] %d slabs: %zu of %zu values differ, largest relative difference %.3g\n",
              ranks, differing, covered, worst);
  EXPECT_EQ(whole.rgb.size(), split.rgb.size());
  return {worst, differing};
}

/// The single-process load, view and image of a scene.
struct Whole {
  std::shared_ptr<const SceneData> data;
  View view;
  RenderedImage image;
};
Whole renderWhole(const SceneDesc& desc) {
  Whole w;
  w.data = loadSceneData(desc);
  w.view = makeView(*w.data, desc);
  w.image = renderImage(*w.data, w.view);
  return w;
}

/// One rank's parts from the field it loaded for `slab` (a window or crop of the whole): its
/// extent and fit must be the whole's, its normalisation is the whole's (an allreduce in MPI).
std::vector<RayPartial> slabParts(const Whole& w, const SceneDesc& desc, Field field,
                                  const OwnedSlab& slab) {
  const auto mine = buildSceneData(desc, std::move(field));
  EXPECT_EQ(mine->extentMin, w.data->extentMin);
  EXPECT_EQ(mine->extentMax, w.data->extentMax);
  View view = makeView(*mine, desc);
  view.normalization = w.view.normalization;
  view.camera = w.view.camera;  // a framing camera is the whole's (MPI: distributedVisibleBox)
  return renderPartials(*mine, view, slab);
}

/// Every slab's share of a surface mode's image.
std::vector<RenderedImage> nearestHitSlabs(const Whole& w, int ranks) {
  const Decomposition d = decompose(*w.data, ranks);
  std::vector<RenderedImage> slabs;
  for (int r = 0; r < ranks; ++r) slabs.push_back(renderNearestHitSlab(*w.data, w.view, d.slab(r)));
  return slabs;
}

/// The ranks' parts composited by entry and developed equal `truth` on every channel.
void expectCompositeEquals(const RenderedImage& truth, const SceneData& data, const View& view,
                           const std::vector<std::vector<RayPartial>>& parts) {
  std::vector<RayPartial> composite(parts[0].size());
  for (std::size_t i = 0; i < composite.size(); ++i) {
    std::vector<RayPartial> ray;
    for (const auto& p : parts) ray.push_back(p[i]);
    composite[i] = compositeByEntry(ray.data(), int(ray.size()), view.model.tau);
  }
  const RenderedImage split = developPartials(data, view, composite);
  for (std::size_t c = 0; c < truth.channels.size(); ++c)
    EXPECT_EQ(truth.channels[c].second, split.channels[c].second)
        << truth.channels[c].first << ", " << parts.size() << " ranks";
}

/// A 20×16×12 raw field (written into dir) seen from the iso view at 48×40, with `extra`
/// merged in.
json rippleScene(TempDir& dir, const json& extra) {
  test::writeRawFloat(dir.file("v.raw"), 20, 16, 12, [](int i, int j, int k) {
    return std::sin(0.4 * i) * std::cos(0.3 * j) + 0.05 * k * k;
  });
  json scene = {
      {"field", {{"type", "raw"}, {"file", "v.raw"}, {"dims", {20, 16, 12}}, {"dtype", "float32"}}},
      {"camera", {{"view", "iso"}}},
      {"image", {{"width", 48}, {"height", 40}}}};
  scene.merge_patch(extra);
  return scene;
}

json withClipAndBound(json scene, const std::string& bound) {
  scene["clip"] = json::array({{{"point", {0.5, 0.5, 0.55}}, {"normal", {0.3, 0.2, 1}}}});
  scene["bounds"] = json::array({{{"mesh", bound}}});
  return scene;
}

TEST(Slabs, ADenseGridSplitsExactly) {
  TempDir dir;
  test::writeRawFloat(dir.file("v.raw"), 20, 16, 12, [](int i, int j, int k) {
    return std::sin(0.4 * i) * std::cos(0.3 * j) + 0.05 * k * k;
  });
  // An attribute on its own, coarser lattice over the same extent (docs/design.md §1b).
  test::writeRawFloat(dir.file("t.raw"), 11, 9, 7,
                      [](int i, int j, int k) { return 300 + 40 * i - 25 * j + 3 * k * k; });
  test::writeObj(dir.file("ball.obj"), test::icosphere(Vec3d(10, 8, 6), 7, 3));
  json scene = {{"field",
                 {{"type", "raw"},
                  {"file", "v.raw"},
                  {"dims", {20, 16, 12}},
                  {"dtype", "float32"},
                  {"attributes",
                   {{"T",
                     {{"type", "raw"},
                      {"file", "t.raw"},
                      {"dims", {11, 9, 7}},
                      {"dtype", "float32"},
                      {"spacing", {1.9, 1.875, 11.0 / 6}}}}}}}},
                {"camera", {{"view", "iso"}}},
                {"image", {{"width", 48}, {"height", 40}}},
                {"model", {{"tau", 3.0}, {"gamma", 2.0}, {"step", 0.37}}}};
  scene = withClipAndBound(scene, "ball.obj");
  scene["clip"][0]["point"] = {10, 8, 7};
  for (int ranks : {2, 3}) {
    auto [worst, differing] = slabDifference(scene, dir.file("scene.json"), ranks);
    EXPECT_LT(worst, 1e-6) << ranks << " slabs; " << differing << " values differ";
    // With a phase function and lights too.
    json lit = scene;
    lit["lights"] = json::array({{{"direction", {0.3, 0.5, 0.8}}}});
    auto [worstLit, differingLit] = slabDifference(lit, dir.file("scene.json"), ranks);
    EXPECT_LT(worstLit, 1e-6) << ranks << " slabs, lit; " << differingLit << " values differ";
  }
}

TEST(Slabs, ATetMeshSplitsExactly) {
  TempDir dir;
  const test::FemMesh mesh = test::kuhnMesh({4, 3, 3}, 0.25, Vec3d(0, 0, 0), [](const Vec3d& x) {
    return 1 + 2 * x[0] - x[1] + 0.5 * x[2] * x[2];
  });
  test::writeText(dir.file("m.vtk"), test::legacyVtk(mesh, false));
  // An attribute on its own finer mesh over the same box (docs/design.md §1b).
  const test::FemMesh other = test::kuhnMesh({8, 6, 6}, 0.125, Vec3d(0, 0, 0), [](const Vec3d& x) {
    return 5 - 3 * x[0] + 4 * x[1] * x[2];
  });
  test::writeText(dir.file("t.vtk"), test::legacyVtk(other, false));
  test::writeObj(dir.file("ball.obj"), test::icosphere(Vec3d(0.5, 0.4, 0.4), 0.45, 3));
  json scene = {{"field",
                 {{"type", "mesh"},
                  {"file", "m.vtk"},
                  {"attributes", {{"T", {{"type", "mesh"}, {"file", "t.vtk"}}}}}}},
                {"camera", {{"view", "iso"}}},
                {"image", {{"width", 40}, {"height", 36}}},
                {"model", {{"tau", 2.0}, {"gamma", 3.0}}}};
  scene = withClipAndBound(scene, "ball.obj");
  scene["clip"][0]["point"] = {0.5, 0.4, 0.5};
  for (int ranks : {2, 3}) {
    auto [worst, differing] = slabDifference(scene, dir.file("scene.json"), ranks);
    EXPECT_LT(worst, 1e-6) << ranks << " slabs; " << differing << " values differ";
  }
}

TEST(Slabs, ASparseVdbSplitsExactly) {
  const std::string smoke = std::string(FIELDRAY_SOURCE_DIR) + "/../shared/data/vdb/smoke.vdb";
  if (!std::filesystem::exists(smoke)) GTEST_SKIP() << "no " << smoke;
  TempDir dir;
  json scene = {{"field", {{"type", "vdb"}, {"file", smoke}, {"range", {0, 1.5}}}},
                {"camera", {{"eye", {0.9, 0.3, 1.2}}, {"target", {0, -0.1, 0}}}},
                {"image", {{"width", 64}, {"height", 64}}},
                {"model", {{"tau", 2.0}, {"gamma", 5.0}}},
                {"clip", json::array({{{"point", {5, 0, 0}}, {"normal", {1, 0, 0.3}}}})}};
  for (int ranks : {2, 3}) {
    auto [worst, differing] = slabDifference(scene, dir.file("scene.json"), ranks);
    EXPECT_LT(worst, 1e-6) << ranks << " slabs; " << differing << " values differ";
  }
}

TEST(Slabs, RawSlabsReadOnlyTheirSlicesAndStillSplitExactly) {
  TempDir dir;
  const int nx = 14, ny = 12, nz = 30;
  test::writeRawFloat(dir.file("v.raw"), nx, ny, nz, [](int i, int j, int k) {
    return std::sin(0.5 * i) * std::cos(0.4 * j) + 0.02 * k * k - 0.3 * std::sin(0.2 * k * i);
  });
  const json scene = {{"field",
                       {{"type", "raw"},
                        {"file", "v.raw"},
                        {"dims", {nx, ny, nz}},
                        {"dtype", "float32"},
                        {"range", {-1, 15}}}},
                      {"camera", {{"eye", {1.6, 0.5, 0.4}}, {"target", {0, 0, 0}}}},
                      {"image", {{"width", 48}, {"height", 40}}},
                      {"model", {{"tau", 2.0}, {"gamma", 1.5}, {"step", 0.4}}},
                      {"lights", json::array({{{"direction", {0.3, 0.5, 0.8}}}})}};
  const SceneDesc desc = parseScene(scene, dir.file("scene.json"));
  const Whole w = renderWhole(desc);
  for (int ranks : {2, 3}) {
    const auto d = decomposeRawField(desc, ranks);
    ASSERT_TRUE(d.has_value());
    std::vector<std::vector<RayPartial>> parts;
    std::size_t slices = 0;
    for (int r = 0; r < ranks; ++r) {
      const auto [k0, k1] = rawSlabSlices(desc, *d, r);
      slices += std::size_t(k1 - k0 + 1);
      parts.push_back(
          slabParts(w, desc, Field(loadRawFieldSlices(desc.field, k0, k1)), d->slab(r)));
    }
    EXPECT_LT(slices, std::size_t(nz) + std::size_t(ranks) * 12)
        << "each rank reads its slab and a ghost layer";
    expectCompositeEquals(w.image, *w.data, w.view, parts);
  }
}

TEST(Slabs, DenseGridsCroppedAfterReadingStillSplitExactly) {
  TempDir dir;
  const int nx = 34, ny = 12, nz = 10;  // longest along x: not a byte range of the file
  test::writeRawFloat(dir.file("v.raw"), nx, ny, nz, [](int i, int j, int k) {
    return std::sin(0.4 * i) * std::cos(0.5 * j) + 0.04 * k * i;
  });
  const json scene = {{"field",
                       {{"type", "raw"},
                        {"file", "v.raw"},
                        {"dims", {nx, ny, nz}},
                        {"dtype", "float32"},
                        {"spacing", {1, 1.2, 1.5}}}},
                      {"camera", {{"view", "iso"}}},
                      {"image", {{"width", 48}, {"height", 40}}},
                      {"model", {{"tau", 3.0}, {"gamma", 1.5}, {"step", 0.45}}},
                      {"lights", json::array({{{"direction", {0.3, 0.5, 0.8}}}})}};
  const SceneDesc desc = parseScene(scene, dir.file("scene.json"));
  const Whole w = renderWhole(desc);
  for (int ranks : {2, 3}) {
    std::vector<std::vector<RayPartial>> parts;
    std::size_t samples = 0;
    for (int r = 0; r < ranks; ++r) {
      Field field = loadField(desc.field);
      const auto d = cropDenseGrid(desc, field, ranks, r);
      ASSERT_TRUE(d.has_value());
      EXPECT_EQ(d->axis, 0);
      samples += std::get<GridField>(field).samples.size();
      parts.push_back(slabParts(w, desc, std::move(field), d->slab(r)));
    }
    EXPECT_LT(samples, std::size_t(nx + 8 * ranks) * ny * nz)
        << "each rank keeps its slab and a ghost";
    expectCompositeEquals(w.image, *w.data, w.view, parts);
  }
}

TEST(Slabs, SegySlabsReadOnlyTheirTracesAndStillSplitExactly) {
  const std::string f3 = std::string(FIELDRAY_SOURCE_DIR) + "/../shared/data/seismic/f3.sgy";
  if (!std::filesystem::exists(f3)) GTEST_SKIP() << "no " << f3;
  TempDir dir;
  // Spacing 10 along the inlines makes them the longest axis: slabs are inline ranges; with
  // unit spacing the samples (time) are, and slabs are sample windows of every trace.
  for (const json& spacing : {json{1, 10, 1}, json{1, 1, 1}}) {
    for (const char* value : {"abs", "envelope"}) {
      const json scene = {
          {"field", {{"type", "segy"}, {"file", f3}, {"value", value}, {"spacing", spacing}}},
          {"camera", {{"view", "iso"}}},
          {"image", {{"width", 48}, {"height", 40}}},
          {"model", {{"tau", 3.0}, {"gamma", 1.5}}}};
      const SceneDesc desc = parseScene(scene, dir.file("scene.json"));
      const Whole w = renderWhole(desc);
      for (int ranks : {2, 3}) {
        std::vector<std::vector<RayPartial>> parts;
        std::size_t samples = 0, whole = std::get<GridField>(w.data->field).samples.size();
        for (int r = 0; r < ranks; ++r) {
          std::optional<LatticeSlab> slab;
          GridField grid = loadSegyField(
              desc.field, [&](const Affine& m, const int dims[3]) -> std::optional<LatticeWindow> {
                slab = latticeSlab(desc, m, dims, Vec3d(0, 0, 0),
                                   Vec3d(dims[0] - 1, dims[1] - 1, dims[2] - 1), ranks, r);
                return LatticeWindow{slab->decomposition.axis, slab->k0, slab->k1};
              });
          ASSERT_TRUE(slab.has_value());
          EXPECT_EQ(slab->decomposition.axis, spacing[1] == 10 ? 1 : 2);
          EXPECT_LT(grid.samples.size(), whole)
              << "rank " << r << " reads only its traces or samples";
          samples += grid.samples.size();
          parts.push_back(slabParts(w, desc, Field(std::move(grid)), slab->decomposition.slab(r)));
        }
        EXPECT_LT(samples, std::size_t(ranks) * whole);
        expectCompositeEquals(w.image, *w.data, w.view, parts);
      }
    }
  }
}

TEST(Slabs, VdbSlabsReadOnlyTheirBoxAndStillSplitExactly) {
  const std::string smoke = std::string(FIELDRAY_SOURCE_DIR) + "/../shared/data/vdb/smoke.vdb";
  if (!std::filesystem::exists(smoke)) GTEST_SKIP() << "no " << smoke;
  TempDir dir;
  const json scene = {{"field", {{"type", "vdb"}, {"file", smoke}}},
                      {"camera", {{"eye", {0.9, 0.3, 1.2}}, {"target", {0, -0.1, 0}}}},
                      {"image", {{"width", 64}, {"height", 64}}},
                      {"model", {{"tau", 2.0}, {"gamma", 5.0}}},
                      {"lights", json::array({{{"direction", {0.3, 0.5, 0.8}}}})}};
  const SceneDesc desc = parseScene(scene, dir.file("scene.json"));
  const Whole w = renderWhole(desc);
  const auto topology = readVdbTopology(desc.field);
  ASSERT_TRUE(topology.has_value());
  for (int ranks : {2, 3}) {
    const Decomposition d = decomposeSparseVdb(desc, *topology, ranks);
    std::vector<std::vector<RayPartial>> parts;
    std::size_t leaves = 0;
    for (int r = 0; r < ranks; ++r) {
      const VdbClip clip = vdbSlabClip(desc, *topology, d, r);
      SparseGridField field = loadSparseVdbField(desc.field, &clip);
      leaves += field.samples.leafCount();
      parts.push_back(slabParts(w, desc, Field(std::move(field)), d.slab(r)));
    }
    const std::size_t all = std::get<SparseGridField>(w.data->field).samples.leafCount();
    EXPECT_LT(leaves, all + all / 2) << "each slab reads its own box and a ghost layer";
    expectCompositeEquals(w.image, *w.data, w.view, parts);
  }
}

TEST(Slabs, ThresholdSurfacesTakeTheNearestSlabsHit) {
  TempDir dir;
  const json scene = rippleScene(dir, {{"mode", "threshold"},
                                       {"threshold", {{"value", 2.5}, {"color", "value"}}},
                                       {"model", {{"step", 0.37}}}});
  const SceneDesc desc = parseScene(scene, dir.file("scene.json"));
  const Whole w = renderWhole(desc);
  for (int ranks : {2, 3}) {
    const std::vector<RenderedImage> slabs = nearestHitSlabs(w, ranks);
    RenderedImage split = slabs[0];
    std::size_t hits = 0, fromOthers = 0;
    for (std::size_t i = 0; i < split.rgb.size() / 3; ++i) {
      int best = 0;
      float nearest = HUGE_VALF;
      for (int r = 0; r < ranks; ++r)
        if (slabs[std::size_t(r)].channels[1].second[i] > 0 &&
            slabs[std::size_t(r)].channels[0].second[i] < nearest)
          nearest = slabs[std::size_t(r)].channels[0].second[i], best = r;
      hits += nearest < HUGE_VALF;
      fromOthers += best > 0;
      for (int c = 0; c < 3; ++c) split.rgb[3 * i + c] = slabs[std::size_t(best)].rgb[3 * i + c];
      for (std::size_t c = 0; c < split.channels.size(); ++c)
        split.channels[c].second[i] = slabs[std::size_t(best)].channels[c].second[i];
    }
    EXPECT_GT(hits, 100u);
    EXPECT_GT(fromOthers, 20u) << "hits come from more than one slab";
    EXPECT_EQ(split.rgb, w.image.rgb) << ranks << " slabs";
    for (std::size_t c = 0; c < split.channels.size(); ++c)
      EXPECT_EQ(split.channels[c].second, w.image.channels[c].second) << w.image.channels[c].first;
  }
}

TEST(Slabs, SlicePlanesAreDrawnByTheSlabThatHoldsThePoint) {
  TempDir dir;
  const json scene =
      rippleScene(dir, {{"mode", "slice"},
                        {"slices",
                         {{"planes", {{{"axis", "x"}, {"at", 0.4}}, {{"axis", "z"}, {"at", 0.6}}}},
                          {"color", "hue"}}}});
  const SceneDesc desc = parseScene(scene, dir.file("scene.json"));
  const Whole w = renderWhole(desc);
  for (int ranks : {2, 3}) {
    const std::vector<RenderedImage> slabs = nearestHitSlabs(w, ranks);
    std::size_t hits = 0;
    for (std::size_t i = 0; i < w.image.rgb.size() / 3; ++i) {
      int owners = 0;
      for (int r = 0; r < ranks; ++r) {
        const RenderedImage& s = slabs[std::size_t(r)];
        if (!(s.channels[2].second[i] > 0)) continue;  // A
        ++owners;
        for (int c = 0; c < 3; ++c) EXPECT_EQ(s.rgb[3 * i + c], w.image.rgb[3 * i + c]);
        for (std::size_t c = 0; c < s.channels.size(); ++c)
          EXPECT_EQ(s.channels[c].second[i], w.image.channels[c].second[i]);
      }
      EXPECT_EQ(owners, w.image.channels[2].second[i] > 0 ? 1 : 0) << "pixel " << i;
      hits += owners;
    }
    EXPECT_GT(hits, 200u);
  }
}

TEST(Slabs, PlanesBalanceTheWeights) {
  const std::vector<double> uniform(100, 1.0);
  const auto planes = balancedPlanes(uniform, 0, 1, 4);
  ASSERT_EQ(planes.size(), 3u);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(planes[std::size_t(k)], 0.25 * (k + 1), 1e-12);
  std::vector<double> skewed(100, 0.0);
  for (int b = 80; b < 100; ++b) skewed[std::size_t(b)] = 1;  // all weight in [0.8, 1]
  const auto cut = balancedPlanes(skewed, 0, 1, 2);
  EXPECT_NEAR(cut[0], 0.9, 1e-12);
}

}  // namespace
}  // namespace fieldray
