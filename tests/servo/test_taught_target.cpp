// Teaching by showing: atomic storage, reload, and refusal when a dependency changed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "vigor/geometry/se3.hpp"
#include "vigor/pose_servo/taught_target.hpp"

using namespace vigor::pose_servo;
namespace fs = std::filesystem;

namespace {
TaughtTarget sample() {
  TaughtTarget t;
  t.camera_from_object = vigor::geometry::from_translation_rotvec({0.01, 0.02, 0.3}, {0.1, 0.2, 0.3});
  t.dependencies.model_hash = "0123456789abcdef";
  t.dependencies.intrinsics = {800, 801, 0, 319.5, 239.5, 640, 480};
  t.dependencies.camera_from_flange = {0, 0, 0.1, 0, 0, 0};
  t.taught_at_ns = 1700000000000000000LL;
  return t;
}
fs::path temp(const std::string& name) {
  return fs::temp_directory_path() / (std::to_string(getpid()) + "_" + name);
}
}  // namespace

TEST(TaughtTarget, SavesAtomicallyAndReloadsExactly) {
  const auto path = temp("target.yaml");
  save_target(path, sample());
  EXPECT_FALSE(fs::exists(path.string() + ".tmp"));
  const auto loaded = load_target(path);
  ASSERT_TRUE(loaded.has_value());
  EXPECT_TRUE(loaded->camera_from_object.matrix().isApprox(sample().camera_from_object.matrix(), 1e-15));
  EXPECT_EQ(dependency_mismatch(loaded->dependencies, sample().dependencies), "");
  EXPECT_EQ(loaded->taught_at_ns, sample().taught_at_ns);
}

TEST(TaughtTarget, MissingFileIsNoTargetAndMalformedFileIsAnError) {
  EXPECT_FALSE(load_target(temp("does-not-exist.yaml")).has_value());
  const auto path = temp("bad.yaml");
  std::ofstream(path) << "camera_from_object: [1, 0, 0]\nmodel_hash: x\n";
  try {
    load_target(path);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("camera_from_object: expected a list of 16 numbers"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find(path.string() + ":1"), std::string::npos) << e.what();
  }
}

TEST(TaughtTarget, ChangedDependenciesAreRefusedWithTheReason) {
  auto now = sample().dependencies;
  now.model_hash = "ffffffffffffffff";
  EXPECT_NE(dependency_mismatch(sample().dependencies, now).find("CAD model changed"),
            std::string::npos);
  now = sample().dependencies;
  now.intrinsics[0] = 808;
  EXPECT_NE(dependency_mismatch(sample().dependencies, now).find("intrinsics"), std::string::npos);
  now = sample().dependencies;
  now.camera_from_flange[2] = 0.105;
  EXPECT_NE(dependency_mismatch(sample().dependencies, now).find("end-effector"),
            std::string::npos);
}

TEST(TaughtTarget, FileHashChangesWithContent) {
  const auto a = temp("a.obj");
  std::ofstream(a) << "v 0 0 0\n";
  const std::string h1 = file_hash(a);
  EXPECT_EQ(h1.size(), 16u);
  std::ofstream(a) << "v 0 0 1\n";
  EXPECT_NE(file_hash(a), h1);
}
