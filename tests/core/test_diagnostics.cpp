// Located warnings (hydra_core/base/diagnostics.h): recorded with their location, summarised once per
// kind, and errors under strict.
#include <gtest/gtest.h>

#include "hydra_core/base/diagnostics.h"
#include "hydra_core/base/error.h"

namespace hf {
namespace {

TEST(Diagnostics, RecordsLocatedWarnings) {
  Diagnostics d;
  d.unsupported(SourceLoc{"a.xml", 4}, "texture type=proc", "procedural texture 'falloff' is not implemented; white is used");
  ASSERT_EQ(d.warnings().size(), 1u);
  EXPECT_EQ(d.warnings()[0].str(), "a.xml:4: warning: procedural texture 'falloff' is not implemented; white is used");
}

TEST(Diagnostics, StrictMakesAWarningAnErrorWithTheSameLocation) {
  Diagnostics d(true);
  try {
    d.unsupported(SourceLoc{"b.xml", 7}, "k", "translucency is ignored");
    FAIL() << "no error under strict";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "b.xml:7: translucency is ignored (an error under --strict)");
  }
  EXPECT_TRUE(d.warnings().empty());
}

TEST(Diagnostics, SummaryGroupsByKindInFirstAppearanceOrder) {
  std::vector<Warning> w;
  for (int i = 0; i < 6; ++i) w.push_back(Warning{SourceLoc{"s.xml", 10 + i}, "opacity", "opacity ignored"});
  w.insert(w.begin() + 2, Warning{SourceLoc{"s.xml", 3}, "dof", "depth of field ignored"});
  auto lines = summarizeWarnings(w);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], "s.xml:10: warning: opacity ignored (and 5 more like it: s.xml:11, s.xml:12, s.xml:13, ...)");
  EXPECT_EQ(lines[1], "s.xml:3: warning: depth of field ignored");
  EXPECT_TRUE(summarizeWarnings({}).empty());
}

}  // namespace
}  // namespace hf

// An error message stays one printable line (control characters of quoted input as \xNN); a message
// of the program's own lines (Error::Lines, failLines) keeps its line breaks, and each of its lines
// is made printable on its own.
TEST(Diagnostics, ErrorMessagesAreOneLineUnlessComposedOfLines) {
  EXPECT_EQ(std::string(hf::Error("file 'a\nb': missing").what()), "file 'a\\x0ab': missing");
  EXPECT_EQ(std::string(hf::Error("estimate\n  12 MiB  film\x1b[2J", hf::Error::Lines{}).what()),
            "estimate\n  12 MiB  film\\x1b[2J");
  try {
    hf::failLines("first\nsecond");
    ADD_FAILURE() << "failLines returned";
  } catch (const hf::Error& e) {
    EXPECT_EQ(std::string(e.what()), "first\nsecond");
  }
}

// The nearest valid name, for "did you mean" messages: a typo within the length-dependent limit.
TEST(Diagnostics, NearestNameFindsLikelyTypos) {
  const std::vector<std::string> names = {"uniform", "omni", "spot", "ies", "diffuse", "val"};
  EXPECT_EQ(hf::nearestName("omnii", names), "omni");
  EXPECT_EQ(hf::nearestName("spto", names), "spot");    // a swap of neighbours is one edit
  EXPECT_EQ(hf::nearestName("vall", names), "val");
  EXPECT_EQ(hf::nearestName("UNIFROM", names), "uniform");
  EXPECT_EQ(hf::nearestName("lambert", names), "");     // nothing close
  EXPECT_EQ(hf::nearestName("x", std::vector<std::string>{}), "");
}
