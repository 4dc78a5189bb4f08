// Importing CAD models as they come: ViSP's .cao (hierarchical, faces from lines, shapes the
// tracker ignores), binary and ASCII STL, and load_model's choice by extension. Each file is
// written by the test; ViSP's own example models are checked too when installed.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>
#include <vigor/scene/model.hpp>
#include <vigor/test/files.hpp>

#include "log_capture.hpp"
#include "test_support.hpp"

namespace vigor::scene {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using vigor::test::error_of;

// A directory of its own per test, removed afterwards.
class ImportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("vigor_import_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) const {
    const auto path = dir_ / name;
    std::filesystem::create_directories(path.parent_path());
    std::ofstream(path, std::ios::binary) << text;
    return path.string();
  }
  std::filesystem::path dir_;
};

// Every face's normal points away from the centre of the model's box: a convex model seen from
// outside.
void expect_outward(const Model& model) {
  const Eigen::Vector3d centre = model.bounding_box().center();
  for (const auto& face : model.faces) {
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (int i : face.vertices)
      centroid += model.vertices[i] / static_cast<double>(face.vertices.size());
    EXPECT_GT(face.plane.head<3>().dot(centroid - centre), 0) << "a face's normal points inwards";
  }
}

// The volume the faces enclose, positive if their normals point outwards.
double volume(const Model& model) {
  double sum = 0;
  const auto& v = model.vertices;
  for (const auto& face : model.faces)
    for (const auto& part : face.convex_parts)
      for (size_t i = 1; i + 1 < part.size(); ++i)
        sum += v[part[0]].dot(v[part[i]].cross(v[part[i + 1]])) / 6.0;
  return sum;
}

void expect_cube(const Model& model) {
  EXPECT_EQ(model.faces.size(), 6u);
  EXPECT_EQ(model.planes.size(), 6u);
  EXPECT_EQ(model.edges.size(), 12u);
  EXPECT_EQ(model.trackable_edges().size(), 12u);
  for (const auto& face : model.faces) EXPECT_EQ(face.vertices.size(), 4u);
  expect_outward(model);
}

// ---- .cao

const char* kCaoCubePoints = R"(8                    # points
 0.000  0.000  0.000 # 0
-0.084  0.000  0.000
-0.084  0.084  0.000
 0.000  0.084  0.000
 0.000  0.000  0.084
-0.084  0.000  0.084
-0.084  0.084  0.084
 0.000  0.084  0.084 # 7
)";

// The cube as ViSP writes it: counter-clockwise seen from outside, comments after values.
std::string cao_cube(const std::string& faces =
                         "6\n4 0 4 5 1 name=front\n4 1 5 6 2\n4 6 7 3 2 useLod=true\n"
                         "4 3 7 4 0\n4 0 1 2 3\n4 7 6 5 4  # last\n",
                     const std::string& tail = "# 3D cylinders\n0\n# 3D circles\n0\n") {
  return std::string("V1\n# 3D points\n") + kCaoCubePoints +
         "# 3D lines\n0\n# faces from lines\n0\n# faces from points\n" + faces + tail;
}

TEST_F(ImportTest, CaoCubeLoadsWithOutwardNormals) {
  test::LogCapture log;
  const Model model = load_cao(write("cube.cao", cao_cube()));
  expect_cube(model);
  EXPECT_EQ(model.name, "cube");
  EXPECT_EQ(log.text(), "") << "nothing to warn about";
}

TEST_F(ImportTest, CaoWindowsLineEndingsAndHeader) {
  std::string text = "#CAO model\n" + cao_cube();
  std::string crlf;
  for (char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  expect_cube(load_model(write("cube_crlf.CAO", crlf)));
}

TEST_F(ImportTest, CaoFacesFromLinesAreChainedInEitherDirection) {
  // The cube's 12 edges as lines (some reversed), its 6 faces from them, and one free line.
  const std::string text =
      std::string("V1\n") + kCaoCubePoints +
      "13\n0 4\n5 4\n5 1\n1 0\n1 2\n6 2\n6 5\n7 6\n3 7\n3 2\n4 7\n0 3\n0 6  # a free line\n"
      "6\n4 0 1 2 3\n4 2 6 5 4\n4 7 8 9 5\n4 8 10 0 11\n4 3 4 9 11\n4 7 6 1 10\n"
      "0\n";
  test::LogCapture log;
  const Model model = load_cao(write("lines.cao", text));
  expect_cube(model);
  EXPECT_THAT(
      log.text(),
      HasSubstr("lines.cao: 1 free 3D line (not part of a face) ignored: only faces' edges are "
                "tracked (line 24)"));
}

TEST_F(ImportTest, CaoHierarchicalModelsLoadTheirPartsRelativeToTheIncludingFile) {
  // Two boxes side by side, the second through a nested include; each file has its own points.
  const std::string box_faces =
      "6\n4 0 4 5 1\n4 1 5 6 2\n4 6 7 3 2\n4 3 7 4 0\n4 0 1 2 3\n4 7 6 5 4\n";
  auto box = [&](double x) {
    std::string points = "8\n";
    for (const auto& p : std::vector<std::array<double, 3>>{{0, 0, 0},
                                                            {-1, 0, 0},
                                                            {-1, 1, 0},
                                                            {0, 1, 0},
                                                            {0, 0, 1},
                                                            {-1, 0, 1},
                                                            {-1, 1, 1},
                                                            {0, 1, 1}})
      points += std::to_string(p[0] * 0.05 + x) + " " + std::to_string(p[1] * 0.05) + " " +
                std::to_string(p[2] * 0.05) + "\n";
    return points + "0\n0\n" + box_faces;
  };
  const std::string main = write("castle.cao",
                                 "#CAO\nV1\nload(\"parts/left.cao\")  # the left "
                                 "box\nload(\"parts/right.cao\")\n0\n0\n0\n0\n0\n0\n");
  write("parts/left.cao", "V1\n" + box(0.0) + "0\n0\n");
  write("parts/right.cao", "V1\nload(\"deeper/box.cao\")\n0\n0\n0\n0\n");
  write("parts/deeper/box.cao", "V1\n" + box(0.2));
  const Model model = load_cao(main);
  EXPECT_EQ(model.faces.size(), 12u);
  EXPECT_EQ(model.trackable_edges().size(), 24u);
  EXPECT_EQ(model.name, "castle");
  EXPECT_NEAR(volume(model), 2 * 0.05 * 0.05 * 0.05, 1e-9) << "both boxes face outwards";
}

TEST_F(ImportTest, CaoInconsistentWindingIsMadeConsistentAndOutward) {
  // Two faces written clockwise: turned over to agree with their neighbours.
  test::LogCapture log;
  const Model model = load_cao(
      write("mixed.cao",
            cao_cube("6\n4 0 4 5 1\n4 2 6 5 1\n4 6 7 3 2\n4 3 7 4 0\n4 3 2 1 0\n4 7 6 5 4\n")));
  expect_cube(model);
  EXPECT_THAT(log.text(), HasSubstr("2 of 6 connected faces ran against their neighbours"));
  // Every face clockwise: the closed surface is turned over.
  const Model inward = load_cao(
      write("inward.cao",
            cao_cube("6\n4 1 5 4 0\n4 2 6 5 1\n4 2 3 7 6\n4 0 4 7 3\n4 3 2 1 0\n4 4 5 6 7\n")));
  expect_cube(inward);
  EXPECT_THAT(log.text(), HasSubstr("had its normals pointing inwards: turned over"));
}

TEST_F(ImportTest, CaoCylindersAndCirclesAreIgnoredWithAWarning) {
  const std::string tail = "# cylinders\n1\n0 6 0.04 name=pin\n# circles\n1\n0.02 7 4 5\n";
  test::LogCapture log;
  const std::string path = write(
      "with_shapes.cao",
      cao_cube("6\n4 0 4 5 1\n4 1 5 6 2\n4 6 7 3 2\n4 3 7 4 0\n4 0 1 2 3\n4 7 6 5 4\n", tail));
  expect_cube(load_cao(path));
  EXPECT_THAT(log.text(), HasSubstr(path + ":26: cylinder not supported, ignored"));
  EXPECT_THAT(log.text(), HasSubstr(path + ":29: circle not supported, ignored"));
  const std::string only =
      write("only_cylinder.cao", "V1\n2\n0 0 0\n0 0 1\n0\n0\n0\n1\n0 1 0.5\n0\n");
  EXPECT_THAT(error_of([&] { load_cao(only); }),
              HasSubstr(only + ": no faces: only 1 cylinders or circles, which are not supported"));
}

TEST_F(ImportTest, CaoOldFilesWithoutCylinderSectionsLoad) {
  expect_cube(load_cao(write(
      "old.cao",
      cao_cube("6\n4 0 4 5 1\n4 1 5 6 2\n4 6 7 3 2\n4 3 7 4 0\n4 0 1 2 3\n4 7 6 5 4\n", ""))));
}

TEST_F(ImportTest, ExportedCaoLoadsBackToTheSameModel) {
  for (const std::string& source : {test::ship_part_path(), test::comb_path()}) {
    const Model model = load_obj(source);
    const std::string path = (dir_ / "exported.cao").string();
    model.export_cao(path);
    test::LogCapture log;
    const Model back = load_cao(path);
    EXPECT_EQ(back.faces.size(), model.faces.size()) << source;
    EXPECT_EQ(back.planes.size(), model.planes.size()) << source;
    EXPECT_EQ(back.edges.size(), model.edges.size()) << source;
    EXPECT_EQ(back.trackable_edges().size(), model.trackable_edges().size()) << source;
    EXPECT_EQ(log.text(), "") << source;
  }
}

TEST_F(ImportTest, CaoErrorsNameFileAndLine) {
  struct Case {
    std::string text;
    std::string error;
  };
  const std::string points3 = "3\n0 0 0\n1 0 0\n0 1 0\n";
  const std::vector<Case> cases = {
      {"V2\n" + points3, ":1: V2 not supported"},
      {"V7\n", ":1: expected the version 'V1' as the first line, got 'V7'"},
      {"# only a comment\n", ":1: file ends where the version 'V1' was expected"},
      {"V1\nthree\n", ":2: expected the number of 3D points (a non-negative integer), got 'three'"},
      {"V1\n-3\n", ":2: expected the number of 3D points (a non-negative integer), got '-3'"},
      {"V1\n3\n0 0 0\n1 0\n", ":4: too few numbers: a 3D point (x y z) needs 3, got 2"},
      {"V1\n3\n0 0 0\n1 0 0 9\n", ":4: too many numbers: a 3D point (x y z) needs 3, got 4"},
      {"V1\n3\n0 0 0\n1 0 0x\n", ":4: expected a number, got '0x'"},
      {"V1\n3\n0 0 0\n1 0 nan\n", ":4: number is NaN or infinite: 'nan'"},
      {"V1\n3\n0 0 0\n1 0 0\n", ":4: file ends where 3D point 2 was expected"},
      {"V1\n" + points3, ":5: file ends where the number of 3D lines was expected"},
      {"V1\n" + points3 + "0\n0\n1\n3 0 1 3\n", ":9: point index 3 out of range (0..2)"},
      {"V1\n" + points3 + "0\n0\n1\n2 0 1\n", ":9: a face needs at least 3 points, got 2"},
      {"V1\n" + points3 + "0\n0\n1\n4 0 1 2\n",
       ":9: too few numbers: a face of 4 points needs 5, got 4"},
      {"V1\n" + points3 + "1\n0 5\n", ":7: point index 5 out of range (0..2)"},
      {"V1\n" + points3 + "3\n0 1\n1 2\n0 2\n1\n3 0 1 3\n",
       ":11: line index 3 out of range (0..2)"},
      {"V1\n" + points3 + "3\n0 1\n1 2\n0 1\n1\n3 0 1 2\n",
       ":11: line 2 does not continue from point 2"},
      {"V1\n" + points3 + "0\n0\n0\n1\n0 9 0.1\n", ":10: point index 9 out of range (0..2)"},
      {"V1\nload(\"missing.cao\")\n0\n0\n0\n0\n", ":2: load(\"missing.cao\"): cannot read"},
      {"V1\nload(\"cycle.cao\")\n0\n0\n0\n0\n", ":2: load(\"cycle.cao\"): include cycle"},
  };
  for (const auto& c : cases) {
    const std::string path = write("cycle.cao", c.text);
    EXPECT_THAT(error_of([&] { load_cao(path); }), HasSubstr(path + c.error)) << c.text;
  }
  EXPECT_THAT(error_of([&] { load_cao((dir_ / "absent.cao").string()); }),
              HasSubstr("absent.cao: cannot open file"));
}

// ---- STL

struct Triangle {
  std::array<float, 3> normal;
  std::array<std::array<float, 3>, 3> v;
};

// The unit cube (0.1 m) as 12 triangles, counter-clockwise seen from outside.
std::vector<Triangle> stl_cube() {
  const float s = 0.1f;
  const std::array<std::array<float, 3>, 8> p = {
      {{0, 0, 0}, {s, 0, 0}, {s, s, 0}, {0, s, 0}, {0, 0, s}, {s, 0, s}, {s, s, s}, {0, s, s}}};
  const int quads[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                           {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  const std::array<float, 3> normals[6] = {{0, 0, -1}, {0, 0, 1}, {0, -1, 0},
                                           {1, 0, 0},  {0, 1, 0}, {-1, 0, 0}};
  std::vector<Triangle> triangles;
  for (int f = 0; f < 6; ++f) {
    const auto* q = quads[f];
    triangles.push_back({normals[f], {p[q[0]], p[q[1]], p[q[2]]}});
    triangles.push_back({normals[f], {p[q[0]], p[q[2]], p[q[3]]}});
  }
  return triangles;
}

std::string binary_stl(const std::vector<Triangle>& triangles,
                       const std::string& header = "vigor test") {
  std::string data(80, '\0');
  data.replace(0, header.size(), header);
  const auto count = static_cast<std::uint32_t>(triangles.size());
  data.append(reinterpret_cast<const char*>(&count), 4);
  for (const auto& t : triangles) {
    data.append(reinterpret_cast<const char*>(t.normal.data()), 12);
    for (const auto& v : t.v) data.append(reinterpret_cast<const char*>(v.data()), 12);
    data.append(2, '\0');
  }
  return data;
}

std::string ascii_stl(const std::vector<Triangle>& triangles, const std::string& name = "cube") {
  std::string text = "solid " + name + "\n";
  auto xyz = [](const std::array<float, 3>& a) {
    return std::to_string(a[0]) + " " + std::to_string(a[1]) + " " + std::to_string(a[2]);
  };
  for (const auto& t : triangles) {
    text += "  facet normal " + xyz(t.normal) + "\n    outer loop\n";
    for (const auto& v : t.v) text += "      vertex " + xyz(v) + "\n";
    text += "    endloop\n  endfacet\n";
  }
  return text + "endsolid " + name + "\n";
}

TEST_F(ImportTest, BinaryStlCubeMergesIntoSixQuads) {
  test::LogCapture log;
  const Model model = load_stl(write("cube.stl", binary_stl(stl_cube())));
  expect_cube(model);  // 12 trackable edges: the diagonals of the triangulated faces are not
  EXPECT_EQ(model.name, "cube");
  EXPECT_EQ(log.text(), "");
}

TEST_F(ImportTest, BinaryStlWhoseHeaderBeginsWithSolidIsReadAsBinary) {
  expect_cube(
      load_model(write("solid.STL", binary_stl(stl_cube(), "solid exported by a CAD tool"))));
}

TEST_F(ImportTest, AsciiStlCubeMergesIntoSixQuads) {
  const Model model = load_stl(write("part.stl", ascii_stl(stl_cube(), "block")));
  expect_cube(model);
  EXPECT_EQ(model.name, "block");
}

TEST_F(ImportTest, StlNormalsAreOnlyAHint) {
  auto triangles = stl_cube();
  for (auto& t : triangles)
    for (auto& c : t.normal) c = -c;
  test::LogCapture log;
  const std::string path = write("flipped_normals.stl", binary_stl(triangles));
  expect_cube(load_stl(path));
  EXPECT_THAT(
      log.text(),
      HasSubstr(path + ": 12 of 12 facets' stored normals disagree with their vertex order: the "
                       "orientation follows the vertex order"));
}

TEST_F(ImportTest, StlNearlyEqualVerticesAreWelded) {
  auto triangles = stl_cube();
  triangles[3].v[1][0] = std::nextafter(triangles[3].v[1][0], 1.0f);  // one float step away
  test::LogCapture log;
  const std::string path = write("noisy.stl", binary_stl(triangles));
  expect_cube(load_stl(path));
  EXPECT_THAT(log.text(), HasSubstr("1 duplicate vertices"));
}

TEST_F(ImportTest, StlErrors) {
  const std::string binary = binary_stl(stl_cube());
  const std::string truncated = write("truncated.stl", binary.substr(0, binary.size() - 7));
  EXPECT_THAT(
      error_of([&] { load_stl(truncated); }),
      HasSubstr(
          truncated +
          ": binary STL of 12 triangles must be 84 + 50 x 12 = 684 bytes, the file has 677 bytes"));
  // A truncated binary file whose header begins with "solid", as many CAD exporters write it:
  // still a binary STL of the wrong size, not "malformed ASCII".
  const std::string solid_binary = binary_stl(stl_cube(), "solid exported by a CAD tool");
  const std::string truncated_solid =
      write("truncated_solid.stl", solid_binary.substr(0, solid_binary.size() - 7));
  EXPECT_THAT(error_of([&] { load_stl(truncated_solid); }),
              HasSubstr(": binary STL of 12 triangles must be 84 + 50 x 12 = 684 bytes"));
  const std::string tiny = write("tiny.stl", "abc");
  EXPECT_THAT(error_of([&] { load_stl(tiny); }), HasSubstr(tiny + ": not an STL file: 3 bytes"));
  const std::string ascii = ascii_stl(stl_cube());
  struct Case {
    std::string text;
    std::string error;
  };
  const std::vector<Case> cases = {
      {"solid x\nfacet normal 0 0 1\nouter loops\n",
       ":3: expected 'outer loop', got 'outer loops'"},
      {"solid x\nfacet normal 0 0\n", ":2: 'facet normal' expects 3 numbers, got 2"},
      {"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 z\n", ":4: expected a number, got 'z'"},
      {"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n",
       ":6: a facet needs 3 vertices, got 2"},
      {"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n",
       ":4: file ends where 'vertex' or 'endloop' was expected"},
      {ascii.substr(0, ascii.rfind("endsolid")),
       ":85: file ends where 'facet normal' or 'endsolid' was expected"},
      {"solid x\nendsolid x\n", ": no faces"},
  };
  for (const auto& c : cases) {
    const std::string path = write("bad.stl", c.text);
    EXPECT_THAT(error_of([&] { load_stl(path); }), HasSubstr(path + c.error)) << c.text;
  }
}

// ---- load_model

TEST_F(ImportTest, LoadModelChoosesTheReaderByExtension) {
  const std::string obj = write("tri.OBJ", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_EQ(load_model(obj).faces.size(), 1u);
  const std::string ply = write("part.ply", "ply\n");
  const std::string error = error_of([&] { load_model(ply); });
  EXPECT_THAT(error, HasSubstr(ply + ": unsupported model format '.ply'"));
  EXPECT_THAT(error, HasSubstr(".obj"));
  EXPECT_THAT(error, HasSubstr(".cao"));
  EXPECT_THAT(error, HasSubstr(".stl"));
  EXPECT_THAT(error_of([&] { load_model(write("noext", "")); }), HasSubstr("(no extension)"));
}

// ---- ViSP's example models, where the visp-images-data package is installed (not in CI)

const std::string kViSPImages = "/usr/share/visp-images-data/ViSP-images";

TEST(ViSPModels, LoadAsViSPDraws) {
  if (!std::filesystem::exists(kViSPImages)) GTEST_SKIP() << kViSPImages << " not installed";
  {
    test::LogCapture log;
    const Model cube = load_model(kViSPImages + "/mbt/cube.cao");
    expect_cube(cube);
    EXPECT_EQ(log.text(), "");
  }
  {
    test::LogCapture log;
    const Model cube = load_model(kViSPImages + "/mbt/cube_and_cylinder.cao");
    expect_cube(cube);
    EXPECT_THAT(log.text(), HasSubstr("cube_and_cylinder.cao:28: cylinder not supported, ignored"));
  }
  for (const char* name :
       {"cylinder_cao_model_linux_line_ending.cao", "cylinder_cao_model_windows_line_ending.cao"}) {
    EXPECT_THAT(error_of([&] { load_model(kViSPImages + "/mbt-cao/" + name); }),
                HasSubstr(": no faces: only 2 cylinders or circles, which are not supported"));
  }
  {
    // The open box of the castle simulation: four faces, their normals outwards; its "top" points
    // repeat two of the "right" ones.
    test::LogCapture log;
    const Model box = load_model(kViSPImages + "/mbt-depth/Castle-simu/Models/cube.cao");
    EXPECT_EQ(box.faces.size(), 4u);
    EXPECT_EQ(box.edges.size(), 11u);
    EXPECT_THAT(
        log.text(),
        HasSubstr(
            "cube.cao: 2 duplicate vertices (closer than 1.73e-08 m) welded, the first line 18 "
            "onto line 13"));
    expect_outward(box);
    std::printf("castle-simu cube: %zu faces, %zu planes, %zu edges (%zu trackable)\n%s",
                box.faces.size(), box.planes.size(), box.edges.size(), box.trackable_edges().size(),
                log.text().c_str());
  }
  {
    // The castle: a floor whose point 02 is 70 um below the others, four tower walls of which the
    // left one is 0.75 mm out of plane; floor and tower do not share points.
    test::LogCapture log;
    const Model castle = load_model(kViSPImages + "/mbt-depth/Castle-simu/Models/chateau.cao");
    EXPECT_THAT(log.text(),
                HasSubstr("chateau_floor.cao:25: non-planar face: a vertex is 3.74e-05 m from its "
                          "best-fit plane (tolerance 1e-05 m): split into 4 triangles"));
    EXPECT_THAT(log.text(),
                HasSubstr("chateau_tower.cao:33: non-planar face: a vertex is 0.00075 m"));
    EXPECT_EQ(castle.faces.size(), 8u);
    EXPECT_EQ(castle.planes.size(), 8u);
    EXPECT_EQ(castle.edges.size(), 21u);
    EXPECT_EQ(castle.trackable_edges().size(), 18u)
        << "the triangles' diagonals are not feature edges";
    std::printf("castle: %zu faces, %zu planes, %zu edges (%zu trackable)\n%s", castle.faces.size(),
                castle.planes.size(), castle.edges.size(), castle.trackable_edges().size(),
                log.text().c_str());
    for (const auto& face : castle.faces)
      std::printf("  face of %zu vertices, normal %.3f %.3f %.3f\n", face.vertices.size(),
                  face.plane[0], face.plane[1], face.plane[2]);
  }
}

}  // namespace
}  // namespace vigor::scene
