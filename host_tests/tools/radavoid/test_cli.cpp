#include <gtest/gtest.h>

#include "cli.hpp"

namespace radavoid::tools {
namespace {

const std::vector<OptionSpec> kSpecs = {
    {"port", true, "DEV", "device"}, {"baud", true, "B", "rate"}, {"verbose", false, "", "more output"}};

TEST(Cli, ParsesValuesFlagsAndEqualsForm) {
  const char* argv[] = {"radavoid", "capture", "--port", "/dev/ttyUSB0", "--baud=230400", "--verbose", "dir"};
  Args a;
  ASSERT_TRUE(a.parse(7, argv, 2, kSpecs)) << a.error();
  EXPECT_EQ(a.get("port").value(), "/dev/ttyUSB0");
  unsigned long long baud = 0;
  EXPECT_TRUE(a.get_u64("baud", 300, 4'000'000, baud));
  EXPECT_EQ(baud, 230400U);
  EXPECT_TRUE(a.has("verbose"));
  ASSERT_EQ(a.positional().size(), 1U);
}

TEST(Cli, RejectsUnknownDuplicateMissingAndOutOfRange) {
  Args a;
  const char* unknown[] = {"r", "c", "--prot", "x"};
  EXPECT_FALSE(a.parse(4, unknown, 2, kSpecs));
  EXPECT_EQ(a.error(), "unknown option --prot");
  Args b;
  const char* twice[] = {"r", "c", "--port", "x", "--port", "y"};
  EXPECT_FALSE(b.parse(6, twice, 2, kSpecs));
  Args c;
  const char* missing[] = {"r", "c", "--port"};
  EXPECT_FALSE(c.parse(3, missing, 2, kSpecs));
  EXPECT_EQ(c.error(), "option --port needs a value (DEV)");
  Args d;
  const char* bad[] = {"r", "c", "--baud", "-5"};
  ASSERT_TRUE(d.parse(4, bad, 2, kSpecs));
  unsigned long long baud = 115200;
  EXPECT_FALSE(d.get_u64("baud", 300, 4'000'000, baud));
  EXPECT_EQ(baud, 115200U);
  EXPECT_EQ(d.error(), "--baud -5: expected an integer in 300..4000000");
  Args e;
  const char* flag_value[] = {"r", "c", "--verbose=yes"};
  EXPECT_FALSE(e.parse(3, flag_value, 2, kSpecs));
}

}  // namespace
}  // namespace radavoid::tools
