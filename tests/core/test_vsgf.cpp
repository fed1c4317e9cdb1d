// The .vsgf mesh reader and writer: flags, round trip, errors, a real file.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

#include "scene_io/hydra/vsgf.h"
#include "test_loader_util.h"

namespace hf {
namespace {

// ---------------------------------------------------------------------------------------------
// .vsgf

// Builds .vsgf bytes by hand (independently of writeVsgf) with the given flags.
std::string handVsgf(uint32_t flags, uint64_t fileSizeField) {
  const uint32_t V = 3, I = 3;
  std::string b;
  auto put = [&](const void* p, size_t n) { b.append(static_cast<const char*>(p), n); };
  put(&fileSizeField, 8);
  put(&V, 4);
  put(&I, 4);
  uint32_t mats = 1;
  put(&mats, 4);
  put(&flags, 4);
  float P[3][4] = {{0, 0, 0, 1}, {1, 0, 0, 1}, {0, 1, 0, 1}};
  put(P, sizeof P);
  if (!(flags & 8)) {
    float N[3][4] = {{0, 0, 2, 0}, {0, 0, 2, 0}, {0, 0, 2, 0}};  // not unit: the parser normalises
    put(N, sizeof N);
  }
  if (flags & 1) {
    float T[3][4] = {{1, 0, 0, 1}, {1, 0, 0, 1}, {1, 0, 0, 1}};
    put(T, sizeof T);
  }
  float UV[3][2] = {{0, 0}, {1, 0}, {0, 1}};
  put(UV, sizeof UV);
  uint32_t idx[3] = {0, 1, 2};
  put(idx, sizeof idx);
  uint32_t mid = 7;
  put(&mid, 4);
  return b;
}

TEST(Vsgf, FlagsSelectTheArrays) {
  for (uint32_t flags : {0u, 1u, 8u, 9u}) {
    SCOPED_TRACE(flags);
    // The fileSize field is ignored (writers disagree): give a wrong one.
    Mesh m = parseVsgf(handVsgf(flags, 12345), "hand.vsgf");
    ASSERT_EQ(m.positions.size(), 3u);
    EXPECT_EQ(m.positions[1].x, 1.0f);
    EXPECT_EQ(m.positions[2].y, 1.0f);
    EXPECT_EQ(m.normals.size(), (flags & 8) ? 0u : 3u);
    if (!(flags & 8)) {
      EXPECT_NEAR(m.normals[0].z, 1.0f, 1e-6f);
    }
    EXPECT_EQ(m.tangents.size(), (flags & 1) ? 3u : 0u);
    ASSERT_EQ(m.texcoords.size(), 3u);
    EXPECT_EQ(m.texcoords[2].y, 1.0f);
    EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2}));
    EXPECT_EQ(m.materialIds, (std::vector<uint32_t>{7}));
  }
}

TEST(Vsgf, WriterRoundTrip) {
  for (bool n : {false, true})
    for (bool t : {false, true}) {
      Mesh a = test::quadMesh(3, 5, n, t);
      Mesh b = parseVsgf(writeVsgf(a), "rt.vsgf");
      EXPECT_EQ(b.positions.size(), 4u);
      EXPECT_EQ(b.normals.size(), n ? 4u : 0u);
      EXPECT_EQ(b.tangents.size(), t ? 4u : 0u);
      EXPECT_EQ(b.indices, a.indices);
      EXPECT_EQ(b.materialIds, a.materialIds);
    }
}

TEST(Vsgf, Errors) {
  std::string good = handVsgf(0, 0);
  EXPECT_THROW(parseVsgf(good.substr(0, 20), "short.vsgf"), Error);
  EXPECT_THROW(parseVsgf(good.substr(0, good.size() - 1), "cut.vsgf"), Error);
  std::string bad = good;
  uint32_t big = 9;
  std::memcpy(&bad[24 + 48 + 48 + 24 + 4], &big, 4);  // second index -> out of range
  try {
    parseVsgf(bad, "bad.vsgf", SourceLoc{"s.xml", 3});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("s.xml:3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos) << e.what();
  }
}

TEST(Vsgf, RealAreaLightFile) {
  std::ifstream f(std::string(HF_SOURCE_DIR) + "/scenes/hydracore3/data/area_light.vsgf", std::ios::binary);
  ASSERT_TRUE(f);
  std::string b((std::istreambuf_iterator<char>(f)), {});
  Mesh m = parseVsgf(b, "area_light.vsgf");
  EXPECT_EQ(m.positions.size(), 4u);
  EXPECT_EQ(m.triangleCount(), 2u);
  EXPECT_EQ(m.normals.size(), 4u);
  EXPECT_EQ(m.tangents.size(), 4u);
  for (const auto& n : m.normals) EXPECT_NEAR(n.y, -1.0f, 1e-5f);  // emits towards -Y
  for (const auto& p : m.positions) EXPECT_EQ(p.y, 0.0f);
}

}  // namespace
}  // namespace hf
