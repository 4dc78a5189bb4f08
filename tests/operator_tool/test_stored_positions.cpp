// The operator's stored joint positions: saved atomically, reloaded exactly, bad files refused
// naming the file and line.
#include <gtest/gtest.h>

#include <filesystem>
#include <cmath>
#include <fstream>

#include "vigor/operator_tool/stored_positions.hpp"

namespace vigor::operator_tool {
namespace {

std::string temp_file(const std::string& name) {
  return (std::filesystem::path(::testing::TempDir()) /
          (name + "_" + std::to_string(::getpid()) + ".yaml"))
      .string();
}

std::string error_of(const std::string& text) {
  const auto path = temp_file("bad_positions");
  std::ofstream(path) << text;
  try {
    StoredPositions::load(path);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(StoredPositions, SaveThenLoadIsExactAndAMissingFileIsEmpty) {
  const auto path = temp_file("positions");
  std::filesystem::remove(path);
  EXPECT_TRUE(StoredPositions::load(path).all().empty());
  StoredPositions s;
  s.set("ready", {0, -0.4, -1.9, 0, -0.8, 0.1234567890123});
  s.set("offset-1", {0.1, -0.3, -1.8, 0.05, -0.7, -0.2});
  s.save(path);
  const auto back = StoredPositions::load(path);
  EXPECT_EQ(back.all(), s.all());
  EXPECT_EQ(back.get("ready")[5], 0.1234567890123);
  for (const auto& f :
       std::filesystem::directory_iterator(std::filesystem::path(path).parent_path())) {
    EXPECT_EQ(f.path().string().find(path + ".tmp"), std::string::npos) << "temporary file left";
  }
}

TEST(StoredPositions, UnknownNameListsTheKnownOnes) {
  StoredPositions s;
  s.set("ready", {0, 0, 0, 0, 0, 0});
  try {
    s.get("home");
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("known: ready"), std::string::npos) << e.what();
  }
}

TEST(StoredPositions, BadValuesAndNamesAreRefused) {
  StoredPositions s;
  EXPECT_THROW(s.set("ready", {0, 0, std::nan(""), 0, 0, 0}), std::runtime_error);
  EXPECT_THROW(s.set("ready", {0, 0, 100, 0, 0, 0}), std::runtime_error);
  EXPECT_THROW(s.set("1st", {0, 0, 0, 0, 0, 0}), std::runtime_error);
  EXPECT_THROW(s.set("a b", {0, 0, 0, 0, 0, 0}), std::runtime_error);
  EXPECT_TRUE(s.all().empty());
}

TEST(StoredPositions, MalformedFilesNameTheLine) {
  EXPECT_NE(error_of("positions:\n  ready: [0, 0, 0]\n").find(":2: positions.ready: expected 6"),
            std::string::npos)
      << error_of("positions:\n  ready: [0, 0, 0]\n");
  EXPECT_NE(error_of("positions:\n  a: [0, 0, 0, 0, 0, 0]\n  b: [0, 0, x, 0, 0, 0]\n")
                .find(":3: positions.b[2]: expected a number, got 'x'"),
            std::string::npos);
  EXPECT_NE(error_of("position:\n  a: [0, 0, 0, 0, 0, 0]\n").find(":1: unknown key 'position'"),
            std::string::npos);
  EXPECT_NE(error_of("positions:\n  ready: [0, 0, .nan, 0, 0, 0]\n").find(":2: position 'ready'"),
            std::string::npos);
  EXPECT_NE(error_of("positions: [\n").find("bad_positions"), std::string::npos);
}

}  // namespace
}  // namespace vigor::operator_tool
