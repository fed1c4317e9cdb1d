// The one parser of numbers and booleans in text (hydra_core/base/number_text.h), as the scene
// builder and ParamSet use it.
#include <gtest/gtest.h>

#include "hydra_core/base/error.h"
#include "hydra_core/base/number_text.h"
#include "hydra_core/base/params.h"

using hf::NumberText;

TEST(NumberText, Floats) {
  float v = -1;
  EXPECT_EQ(hf::parseFloatText("0.5", v), NumberText::Ok);
  EXPECT_EQ(v, 0.5f);
  EXPECT_EQ(hf::parseFloatText("  1e-3 \n", v), NumberText::Ok);
  EXPECT_EQ(v, 1e-3f);
  EXPECT_EQ(hf::parseFloatText("1e-60", v), NumberText::Ok);  // underflows to 0
  EXPECT_EQ(v, 0.0f);
  // rounded once from the decimal value: 0.1 as a float is the nearest float to 0.1
  EXPECT_EQ(hf::parseFloatText("0.1", v), NumberText::Ok);
  EXPECT_EQ(v, 0.1f);
  EXPECT_EQ(hf::parseFloatText("", v), NumberText::NotANumber);
  EXPECT_EQ(hf::parseFloatText("1.5x", v), NumberText::NotANumber);
  EXPECT_EQ(hf::parseFloatText("1 2", v), NumberText::NotANumber);
  EXPECT_EQ(hf::parseFloatText("nan", v), NumberText::NonFinite);
  EXPECT_EQ(hf::parseFloatText("inf", v), NumberText::NonFinite);
  EXPECT_EQ(hf::parseFloatText("1e39", v), NumberText::OutOfRange);
}

TEST(NumberText, IntegersAndBooleans) {
  long i = -1;
  EXPECT_EQ(hf::parseIntText(" 42 ", i), NumberText::Ok);
  EXPECT_EQ(i, 42);
  EXPECT_EQ(hf::parseIntText("2.0", i), NumberText::Ok);  // integral floats, as exporters write them
  EXPECT_EQ(i, 2);
  EXPECT_EQ(hf::parseIntText("1e3", i), NumberText::Ok);
  EXPECT_EQ(i, 1000);
  EXPECT_EQ(hf::parseIntText("2.5", i), NumberText::NotANumber);
  EXPECT_EQ(hf::parseIntText("seven", i), NumberText::NotANumber);
  EXPECT_EQ(hf::parseIntText("3000000000", i), NumberText::OutOfRange);
  bool b = false;
  for (const char* t : {"1", "true", "on", "yes", " true "}) {
    b = false;
    EXPECT_TRUE(hf::parseBoolText(t, b)) << t;
    EXPECT_TRUE(b) << t;
  }
  for (const char* t : {"0", "false", "off", "no"}) {
    b = true;
    EXPECT_TRUE(hf::parseBoolText(t, b)) << t;
    EXPECT_FALSE(b) << t;
  }
  EXPECT_FALSE(hf::parseBoolText("maybe", b));
}

TEST(NumberText, ParamSetReadsThroughIt) {
  hf::ParamSet p;
  const hf::SourceLoc loc{"s.xml", 3};
  p.set("n", "12.0", loc);
  p.set("x", " 0.25", loc);
  p.set("b", "yes", loc);
  p.set("bad", "1.5", loc);
  EXPECT_EQ(p.getInt("n", 0), 12);
  EXPECT_EQ(p.getFloat("x", 0), 0.25f);
  EXPECT_TRUE(p.getBool("b", false));
  try {
    p.getInt("bad", 0);
    FAIL() << "no error";
  } catch (const hf::Error& e) {
    EXPECT_NE(std::string(e.what()).find("s.xml:3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("must be an integer, got '1.5'"), std::string::npos) << e.what();
  }
}
