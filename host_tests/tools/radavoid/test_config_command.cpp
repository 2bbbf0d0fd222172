#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "config_command.hpp"
#include "tool_test_support.hpp"

namespace radavoid::tools {
namespace {

// A file in the running test's own directory (made by its first call).
std::string write_file(const std::string& name, const std::string& text) {
  static std::string dir;
  if (dir != test::test_dir_name()) dir = test::fresh_test_dir();
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(ConfigCommand, ChecksFilesWithTheFirmwareRules) {
  const std::string good = write_file("good.cfg", "chirps_per_frame = 32\ncommand_mode = attitude\n");
  const char* ok[] = {"radavoid", "config", "--check", good.c_str()};
  testing::internal::CaptureStdout();
  EXPECT_EQ(config_main(4, ok), 0);
  const std::string printed = testing::internal::GetCapturedStdout();
  EXPECT_NE(printed.find("chirps_per_frame = 32\n"), std::string::npos);
  EXPECT_NE(printed.find("command_mode = attitude\n"), std::string::npos);

  const std::string bad = write_file("bad.cfg", "chirps_per_frame = 33\n");
  const char* rejected[] = {"radavoid", "config", "--check", bad.c_str()};
  testing::internal::CaptureStderr();
  EXPECT_EQ(config_main(4, rejected), 2);
  EXPECT_NE(testing::internal::GetCapturedStderr().find(
                "line 1: chirps_per_frame = 33: out of range, allowed 8..64, a power of two"),
            std::string::npos);

  const char* missing[] = {"radavoid", "config", "--check", "/nonexistent/x.cfg"};
  EXPECT_EQ(config_main(4, missing), 2);
  const char* nothing[] = {"radavoid", "config"};
  testing::internal::CaptureStderr();
  EXPECT_EQ(config_main(2, nothing), 2);
  (void)testing::internal::GetCapturedStderr();
}

TEST(ConfigCommand, DefaultsPrintAFileThatChecksClean) {
  const char* defaults[] = {"radavoid", "config", "--defaults"};
  testing::internal::CaptureStdout();
  ASSERT_EQ(config_main(3, defaults), 0);
  const std::string text = testing::internal::GetCapturedStdout();
  const std::string path = write_file("defaults.cfg", text);
  const char* check[] = {"radavoid", "config", "--check", path.c_str()};
  testing::internal::CaptureStdout();
  EXPECT_EQ(config_main(4, check), 0);
  EXPECT_EQ(testing::internal::GetCapturedStdout(), text);
}

}  // namespace
}  // namespace radavoid::tools
