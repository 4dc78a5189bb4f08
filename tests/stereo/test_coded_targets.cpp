// The coded targets' code set (aperiodic 8-sector codes with 2..6 bright sectors, known by their
// minimal rotation, ids stable) and their layout file on the workpiece, whose bad versions are
// refused with the file, the line and the key at fault.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <bit>
#include <filesystem>
#include <fstream>
#include <functional>

#include "stereo_fixture.hpp"
#include "vigor/stereo/coded_target.hpp"
#include "vigor/stereo/target_layout.hpp"
#include "vigor/test/files.hpp"

namespace vigor::stereo {
namespace {

using test::error_of;
using test::write_temp_file;

TEST(TargetCodes, AreTheAperiodicCodesWithTwoToSixBrightSectors) {
  const auto& codes = valid_codes();
  ASSERT_EQ(codes.size(), 28u);
  for (std::size_t i = 0; i < codes.size(); ++i) {
    const TargetCode c = codes[i];
    EXPECT_EQ(canonical_code(c), c);
    EXPECT_TRUE(is_aperiodic(c)) << int(c);
    EXPECT_GE(std::popcount(unsigned(c)), 2);
    EXPECT_LE(std::popcount(unsigned(c)), 6);
    if (i > 0) {
      EXPECT_LT(codes[i - 1], c);
    }
  }
  // Every byte: valid exactly when the rule says so.
  for (unsigned b = 0; b < 256; ++b) {
    const auto c = static_cast<TargetCode>(b);
    const int bright = std::popcount(b);
    EXPECT_EQ(code_id(c).has_value(), bright >= 2 && bright <= 6 && is_aperiodic(c)) << b;
  }
  EXPECT_FALSE(is_aperiodic(0x55));  // 01010101: any start reads the same
  EXPECT_FALSE(is_aperiodic(0x33));  // 00110011: period 4
  EXPECT_FALSE(code_id(0x01));       // one bright sector: a spot beside a disk
  EXPECT_FALSE(code_id(0x7F));       // seven: a disk on a bright surface
}

TEST(TargetCodes, AreReadFromAnyStartingSector) {
  for (int id = 0; id < static_cast<int>(valid_codes().size()); ++id) {
    const TargetCode c = code_of(id);
    for (int s = 0; s < 8; ++s) {
      EXPECT_EQ(code_id(rotate_code(c, s)), id) << id << " rotated " << s;
      EXPECT_EQ(canonical_code(rotate_code(c, s)), c);
    }
  }
  EXPECT_EQ(rotate_code(0x03, 1), 0x81);  // bit k of the result is bit k + 1
  EXPECT_EQ(rotate_code(0x03, -1), 0x06);
}

TEST(TargetCodes, IdsAreStable) {
  // The printed targets carry these: a change of the rule or of the order would renumber them.
  const std::vector<TargetCode> golden = {
      0x03, 0x05, 0x07, 0x09, 0x0B, 0x0D, 0x0F, 0x13, 0x15, 0x17, 0x19, 0x1B, 0x1D, 0x1F,
      0x25, 0x27, 0x2B, 0x2D, 0x2F, 0x35, 0x37, 0x3B, 0x3D, 0x3F, 0x57, 0x5B, 0x5F, 0x6F};
  EXPECT_EQ(valid_codes(), golden);
  EXPECT_THROW(code_of(28), std::out_of_range);
  EXPECT_THROW(code_of(-1), std::out_of_range);
}

TargetLayout committed_layout() {
  return load_target_layout(testing::source_path("deploy/models/workpiece_targets.yaml"));
}

TEST(TargetLayoutFile, TheCommittedLayoutIsUsableAndNotCoplanar) {
  const TargetLayout layout = committed_layout();
  EXPECT_EQ(target_layout_problem(layout), "");
  EXPECT_GE(layout.size(), 24u);
  EXPECT_NEAR(layout.radius, 0.008, 1e-12);
  for (const auto& t : layout.targets) EXPECT_NEAR(t.normal.norm(), 1.0, 1e-12);
  // Far from one plane (a projective homography of 3-D points needs that): the smallest
  // principal spread of the centres is centimetres, not millimetres.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& t : layout.targets) mean += t.centre;
  mean /= static_cast<double>(layout.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& t : layout.targets) scatter += (t.centre - mean) * (t.centre - mean).transpose();
  const Eigen::Matrix3d covariance = scatter / static_cast<double>(layout.size());
  const Eigen::Vector3d spread =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(covariance).eigenvalues().cwiseSqrt();
  EXPECT_GT(spread.minCoeff(), 0.05) << spread.transpose();
}

const char* kGood =
    "radius: 0.008\n"
    "targets:\n"
    "  - {id: 0, centre: [0, 0, 0], normal: [0, 0, 1]}\n"
    "  - {id: 5, centre: [0.1, 0, 0], normal: [0, 0, 2]}\n";

TEST(TargetLayoutFile, ReadsWhatItSays) {
  const std::string path = write_temp_file("vigor_targets_good.yaml", kGood);
  const TargetLayout layout = load_target_layout(path);
  ASSERT_EQ(layout.size(), 2u);
  ASSERT_NE(layout.find(5), nullptr);
  EXPECT_EQ(layout.find(5)->centre, Eigen::Vector3d(0.1, 0, 0));
  EXPECT_EQ(layout.find(5)->normal, Eigen::Vector3d(0, 0, 1));  // normalised
  EXPECT_EQ(layout.find(3), nullptr);
}

// Each bad file is refused naming the file, the line and the key.
struct BadFile {
  const char* name;
  std::string text;
  std::vector<std::string> expected;  // substrings of the message
};

TEST(TargetLayoutFile, BadFilesNameTheFileTheLineAndTheKey) {
  const std::string head =
      "radius: 0.008\ntargets:\n  - {id: 0, centre: [0, 0, 0], normal: [0, 0, 1]}\n";
  const std::vector<BadFile> cases = {
      {"unknown_id",
       head + "  - {id: 28, centre: [0.1, 0, 0], normal: [0, 0, 1]}\n",
       {":4:", "targets[1].id: 28 is no valid code (ids 0..27)"}},
      {"negative_id",
       head + "  - {id: -1, centre: [0.1, 0, 0], normal: [0, 0, 1]}\n",
       {":4:", "targets[1].id"}},
      {"fractional_id",
       head + "  - {id: 1.5, centre: [0.1, 0, 0], normal: [0, 0, 1]}\n",
       {":4:", "targets[1].id: not an integer"}},
      {"duplicate_id",
       head + "  - {id: 0, centre: [0.1, 0, 0], normal: [0, 0, 1]}\n",
       {":4:", "targets[1].id: 0 is targets[0]'s too"}},
      {"zero_normal",
       head + "  - {id: 1, centre: [0.1, 0, 0], normal: [0, 0, 0]}\n",
       {":4:", "targets[1].normal: not a direction"}},
      {"short_centre",
       head + "  - {id: 1, centre: [0.1, 0], normal: [0, 0, 1]}\n",
       {":4:", "targets[1].centre: not a list of 3 numbers"}},
      {"nan_centre",
       head + "  - {id: 1, centre: [.nan, 0, 0], normal: [0, 0, 1]}\n",
       {":4:", "targets[1].centre: not finite"}},
      {"word_centre",
       head + "  - {id: 1, centre: [0.1, zero, 0], normal: [0, 0, 1]}\n",
       {":4:", "targets[1].centre: 'zero' is not a number"}},
      {"overlap",
       head + "  - {id: 1, centre: [0.03, 0, 0], normal: [0, 0, 1]}\n",
       {":4:", "targets[1].centre: 30.0 mm from targets[0]'s, less than 56.0 mm"}},
      {"typo",
       head + "  - {id: 1, centre: [0.1, 0, 0], normal: [0, 0, 1], normall: 2}\n",
       {":4:", "targets[1].normall: unknown key"}},
      {"missing_normal",
       head + "  - {id: 1, centre: [0.1, 0, 0]}\n",
       {":4:", "targets[1].normal: missing"}},
      {"no_radius",
       "targets:\n  - {id: 0, centre: [0, 0, 0], normal: [0, 0, 1]}\n",
       {":1:", "radius: missing"}},
      {"zero_radius",
       "radius: 0\ntargets:\n  - {id: 0, centre: [0, 0, 0], normal: [0, 0, 1]}\n",
       {"radius: not a positive length"}},
      {"no_targets", "radius: 0.008\ntargets: []\n", {"targets: none"}},
      {"top_level_typo", std::string(kGood) + "radious: 2\n", {":5:", "radious: unknown key"}},
      {"not_yaml", "radius: [0.008\n", {".yaml:"}},
  };
  for (const auto& c : cases) {
    const std::string path =
        write_temp_file(std::string("vigor_targets_") + c.name + ".yaml", c.text);
    const std::string e = error_of([&] { load_target_layout(path); });
    EXPECT_NE(e.find(path), std::string::npos) << c.name << ": " << e;
    for (const auto& s : c.expected) EXPECT_NE(e.find(s), std::string::npos) << c.name << ": " << e;
  }
  const std::string missing = error_of([] { load_target_layout("/nonexistent/targets.yaml"); });
  EXPECT_NE(missing.find("/nonexistent/targets.yaml: cannot read"), std::string::npos) << missing;
}

TEST(TargetLayoutFile, ALayoutBuiltInCodeIsCheckedAlike) {
  TargetLayout layout;
  layout.targets = {{3, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ()},
                    {3, Eigen::Vector3d(0.2, 0, 0), Eigen::Vector3d::UnitZ()}};
  EXPECT_NE(target_layout_problem(layout).find("targets[1].id: 3 is targets[0]'s too"),
            std::string::npos);
  layout.targets[1].id = 4;
  EXPECT_EQ(target_layout_problem(layout), "");
}

}  // namespace
}  // namespace vigor::stereo
