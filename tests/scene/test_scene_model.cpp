// The OBJ reader and model builder: the mock-up's structure, coplanar merging of triangulated
// meshes, feature edges, and every validation error with file and line.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <vigor/scene/bsp.hpp>
#include <vigor/scene/model.hpp>

#include "log_capture.hpp"
#include "test_support.hpp"

namespace vigor::scene {
namespace {

using ::testing::HasSubstr;

class TempObj {
 public:
  explicit TempObj(const std::string& text) {
    static int counter = 0;
    path_ = (std::filesystem::temp_directory_path() / ("vigor_scene_" + std::to_string(::getpid()) +
                                                       "_" + std::to_string(counter++) + ".obj"))
                .string();
    std::ofstream(path_) << text;
  }
  ~TempObj() { std::filesystem::remove(path_); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

std::string load_error(const std::string& text, const ObjOptions& options = {}) {
  TempObj file(text);
  try {
    load_obj(file.path(), options);
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    EXPECT_THAT(message, HasSubstr(file.path())) << "error must name the file";
    return message.substr(file.path().size());
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return "";
}

const char* kUnitCube = R"(# unit cube, CCW from outside
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
f 1 4 3 2
f 5 6 7 8
f 1 2 6 5
f 2 3 7 6
f 3 4 8 7
f 4 1 5 8
)";

// The unit cube with every face clockwise seen from outside.
std::string inverted_cube() {
  std::string inverted = kUnitCube;
  for (const char* from :
       {"f 1 4 3 2", "f 5 6 7 8", "f 1 2 6 5", "f 2 3 7 6", "f 3 4 8 7", "f 4 1 5 8"}) {
    std::string f(from), reversed = "f";
    std::vector<std::string> parts;
    for (size_t i = 2; i < f.size(); i += 2) parts.push_back(f.substr(i, 1));
    for (auto it = parts.rbegin(); it != parts.rend(); ++it) reversed += " " + *it;
    inverted.replace(inverted.find(f), f.size(), reversed);
  }
  return inverted;
}

// The same cube as 12 triangles, with v/vt/vn forms, groups, materials and smoothing statements.
const char* kTriangulatedCube = R"(mtllib cube.mtl
o cube
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
vt 0 0
vt 1 0
vn 0 0 1
g bottom
usemtl steel
s off
f 1/1 4/2 3/1
f 1/1/1 3/2/1 2/1/1
g top
f 5//1 6//1 7//1
f 5 7 8
f 1 2 6
f 1 6 5
f 2 3 7
f 2 7 6
f -6 -5 -1
f 3 8 7
f 4 1 5
f 4 5 8
)";

TEST(ObjReader, ShipPartHasTheDocumentedStructure) {
  const Model model = load_obj(test::ship_part_path());
  EXPECT_EQ(model.name, "ship_part");
  EXPECT_EQ(model.planes.size(), 12u);
  EXPECT_EQ(model.faces.size(), 17u);  // 2 end caps + 15 sides (one merged: plate side + L web)
  const Eigen::AlignedBox3d box = model.bounding_box();
  EXPECT_NEAR(box.min().x(), -0.12, 1e-12);
  EXPECT_NEAR(box.max().x(), 0.12, 1e-12);
  EXPECT_NEAR(box.min().y(), -0.08, 1e-12);
  EXPECT_NEAR(box.max().y(), 0.08, 1e-12);
  EXPECT_NEAR(box.min().z(), -0.01, 1e-12);
  EXPECT_NEAR(box.max().z(), 0.05, 1e-12);
  // The end caps are merged from 5 rectangles each into one 16-gon (plus T-junction vertices).
  int caps = 0;
  for (const auto& face : model.faces)
    if (std::abs(std::abs(face.plane.x()) - 1) < 1e-12) {
      ++caps;
      EXPECT_EQ(face.convex_parts.size(), 5u);
      EXPECT_GE(face.vertices.size(), 16u);
      EXPECT_TRUE(face.holes.empty());
    }
  EXPECT_EQ(caps, 2);
  // Every edge is between faces at right angles or on the open underside: all trackable.
  for (const auto& e : model.edges) {
    EXPECT_TRUE(e.trackable);
    if (e.right_face >= 0) {
      EXPECT_NEAR(e.dihedral_angle, M_PI / 2, 1e-9);
    }
  }
  // Normals point out of the material: the plate top at z = 0 faces +z.
  bool found_top = false;
  for (const auto& face : model.faces)
    if (std::abs(face.plane.z() - 1) < 1e-12 && std::abs(face.plane[3]) < 1e-12) found_top = true;
  EXPECT_TRUE(found_top);
}

TEST(ObjReader, TriangulatedCubeMergesIntoSixFacesWithTwelveFeatureEdges) {
  TempObj polygons(kUnitCube), triangles(kTriangulatedCube);
  const Model a = load_obj(polygons.path());
  const Model b = load_obj(triangles.path());
  EXPECT_EQ(b.name, "cube");
  for (const Model* m : {&a, &b}) {
    EXPECT_EQ(m->faces.size(), 6u);
    EXPECT_EQ(m->planes.size(), 6u);
    EXPECT_EQ(m->edges.size(), 12u);
    EXPECT_EQ(m->trackable_edges().size(), 12u);
    for (const auto& f : m->faces) EXPECT_EQ(f.vertices.size(), 4u);
    for (size_t f = 0; f < m->faces.size(); ++f)
      EXPECT_NEAR(m->face_area(static_cast<int>(f)), 1.0, 1e-12);
  }
  ObjOptions no_merge;
  no_merge.merge_coplanar = false;
  const Model c = load_obj(triangles.path(), no_merge);
  EXPECT_EQ(c.faces.size(), 12u);
  EXPECT_EQ(c.planes.size(), 6u);
  EXPECT_EQ(c.edges.size(), 18u);
  EXPECT_EQ(c.trackable_edges().size(), 12u) << "diagonals are coplanar: not feature edges";
}

TEST(ObjReader, FeatureAngleThresholdSelectsTrackableEdges) {
  // A roof: two faces meeting at 20 degrees (below the 30 degree default) and a vertical wall.
  const double t = std::tan(10.0 * M_PI / 180.0);
  const std::string text = "v 0 0 0\nv 1 0 " + std::to_string(t) + "\nv 2 0 0\nv 2 1 0\nv 1 1 " +
                           std::to_string(t) + "\nv 0 1 0\nf 1 2 5 6\nf 2 3 4 5\n";
  TempObj file(text);
  const Model model = load_obj(file.path());
  ASSERT_EQ(model.faces.size(), 2u);
  int ridge = -1;
  for (size_t e = 0; e < model.edges.size(); ++e)
    if (model.edges[e].right_face >= 0) ridge = static_cast<int>(e);
  ASSERT_GE(ridge, 0);
  EXPECT_NEAR(model.edges[ridge].dihedral_angle, 20.0 * M_PI / 180.0, 1e-6);
  EXPECT_FALSE(model.edges[ridge].trackable);
  ObjOptions sharp;
  sharp.feature_angle = 15.0 * M_PI / 180.0;
  EXPECT_TRUE(load_obj(file.path(), sharp).edges[ridge].trackable);
  EXPECT_EQ(model.trackable_edges().size(), 6u) << "the boundary edges are trackable";
}

TEST(ObjReader, NonConvexFacesAreSplitIntoConvexParts) {
  // An L-shaped polygon.
  TempObj file("v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\nf 1 2 3 4 5 6\n");
  const Model model = load_obj(file.path());
  ASSERT_EQ(model.faces.size(), 1u);
  EXPECT_GE(model.faces[0].convex_parts.size(), 2u);
  EXPECT_NEAR(model.face_area(0), 3.0, 1e-12);
  EXPECT_EQ(model.edges.size(), 6u);
}

TEST(ObjReader, TJunctionsAreResolved) {
  // A 2x1 rectangle next to two 1x1 squares: the long side meets two short ones.
  TempObj file(
      "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 0 1 0\nv 0 0 -1\nv 1 0 -1\nv 2 0 -1\nv 1 0 0\n"
      "f 1 2 3 4 5\nf 1 6 7 9\nf 9 7 8 2\n");
  const Model model = load_obj(file.path());
  // Faces: the top (z = 0) and the merged front (y = 0). Shared corner edge split at x = 1.
  EXPECT_EQ(model.faces.size(), 2u);
  int shared = 0;
  for (const auto& e : model.edges) shared += e.right_face >= 0;
  EXPECT_EQ(shared, 2);
}

TEST(ObjReader, ErrorsNameFileAndLine) {
  EXPECT_THAT(load_error("v 0 0 0\nv 1 0 0\nv 0 1 nan\nf 1 2 3\n"),
              HasSubstr(":3: number is NaN or infinite"));
  EXPECT_THAT(load_error("v 0 0 0\nv 1 0 0\nv 0 1 inf\nf 1 2 3\n"),
              HasSubstr(":3: number is NaN or infinite"));
  EXPECT_THAT(load_error("v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 4\n"),
              HasSubstr(":5: vertex index 4 out of range"));
  EXPECT_THAT(load_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n"),
              HasSubstr(":4: vertex index -4 out of range"));
  EXPECT_THAT(load_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3/2\n"),
              HasSubstr(":4: texture coordinate index 2 out of range"));
  EXPECT_THAT(load_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n"),
              HasSubstr(":4: vertex index 0 out of range"));
  EXPECT_THAT(load_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3//\n"),
              HasSubstr(":4: malformed face vertex"));
  // A model whose only face is degenerate has nothing left once it is dropped.
  EXPECT_THAT(load_error("v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n"),
              HasSubstr(": no faces left (all were degenerate)"));
  EXPECT_THAT(load_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n"),
              HasSubstr(":4: 'f' needs at least 3 vertices"));
  EXPECT_THAT(load_error("v 0 0 0\nv 1 0 0\nv 0 1 0\ncstype bspline\ncurv 0 1 1 2 3\n"),
              HasSubstr(":4: unsupported statement 'cstype'"));
  EXPECT_THAT(load_error("v 0 0 0\nv 1 0 0\nv 0 1 0\ncurv 0 1 1 2 3\n"),
              HasSubstr(":4: unsupported statement 'curv'"));
  EXPECT_THAT(load_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nsurf 0 1 0 1 1 2 3\n"),
              HasSubstr(":4: unsupported statement 'surf'"));
  EXPECT_THAT(load_error("v 0 0 0\nv 1 0 0\nl 1 2\n"), HasSubstr(":3: unsupported statement 'l'"));
  EXPECT_THAT(load_error("v 0 0 0\nv 1 0 zero\n"), HasSubstr(":2: expected a number, got 'zero'"));
  EXPECT_THAT(load_error("v 0 0\n"), HasSubstr(":1: 'v' expects 3 coordinates"));
  EXPECT_THAT(load_error("# nothing\nv 0 0 0\n"), HasSubstr(": empty model (no faces)"));
  EXPECT_THAT(load_error(""), HasSubstr(": empty model"));
  // A bow tie is not a simple polygon.
  EXPECT_THAT(load_error("v 0 0 0\nv 4 0 0\nv 0 3 0\nv 1 4 0\nf 1 2 3 4\n"),
              HasSubstr(":5: face is not a simple polygon (self-intersecting)"));
  // Two faces running the same way along an edge: inconsistent orientation, refused when repairs
  // are off (repaired by default, see RepairsWithAWarning).
  ObjOptions strict;
  strict.repair_orientation = false;
  EXPECT_THAT(load_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\n", strict),
              HasSubstr(":6: edge v 1 - v 2 is used in the same direction by another face"));
  // Three faces on one edge: not a surface.
  EXPECT_THAT(
      load_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 0 -1 0\nf 1 2 3\nf 2 1 4\nf 1 2 5\n"),
      HasSubstr(":8: edge v 1 - v 2 is shared by 3 faces"));
  // A closed cube with every face clockwise.
  EXPECT_THAT(load_error(inverted_cube(), strict), HasSubstr("normals point inwards"));
}

TEST(ObjReader, MissingFileIsReported) {
  EXPECT_THROW(
      {
        try {
          load_obj("/nonexistent/part.obj");
        } catch (const std::runtime_error& e) {
          EXPECT_THAT(e.what(), HasSubstr("/nonexistent/part.obj: cannot open"));
          throw;
        }
      },
      std::runtime_error);
}

TEST(ObjReader, AcceptsCommentsContinuationsAndCrlf) {
  TempObj file("# header\r\nv 0 0 0 # origin\r\nv 1 0 0\r\nv 0 1 0 1.0\r\nf 1 \\\r\n 2 3\r\n");
  const Model model = load_obj(file.path());
  EXPECT_EQ(model.faces.size(), 1u);
}

TEST(CaoExport, WritesViSPFormatThatRoundTrips) {
  const Model model = load_obj(test::ship_part_path());
  const std::string path =
      (std::filesystem::temp_directory_path() / "vigor_ship_part.cao").string();
  model.export_cao(path);
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "V1");
  // Parse back: points, then 0 lines, 0 faces from lines, faces from points.
  auto next_data_line = [&]() {
    while (std::getline(in, line))
      if (!line.empty() && line[0] != '#') return line;
    return std::string();
  };
  const int points = std::stoi(next_data_line());
  ASSERT_EQ(points, static_cast<int>(model.vertices.size()));
  std::vector<Eigen::Vector3d> vertices;
  for (int i = 0; i < points; ++i) {
    std::istringstream s(next_data_line());
    Eigen::Vector3d v;
    s >> v.x() >> v.y() >> v.z();
    vertices.push_back(v);
    EXPECT_LT((v - model.vertices[i]).norm(), 1e-9);
  }
  EXPECT_EQ(next_data_line(), "0");
  EXPECT_EQ(next_data_line(), "0");
  const int faces = std::stoi(next_data_line());
  ASSERT_EQ(faces, static_cast<int>(model.faces.size()));
  for (int f = 0; f < faces; ++f) {
    std::istringstream s(next_data_line());
    int count;
    s >> count;
    ASSERT_EQ(count, static_cast<int>(model.faces[f].vertices.size()));
    for (int i = 0; i < count; ++i) {
      int index;
      s >> index;
      EXPECT_EQ(index, model.faces[f].vertices[i]);
    }
  }
  EXPECT_EQ(next_data_line(), "0");
  EXPECT_EQ(next_data_line(), "0");
  std::filesystem::remove(path);
  EXPECT_THROW(model.export_cao("/nonexistent/dir/x.cao"), std::runtime_error);
}

TEST(BuildModel, InMemoryPolygonsUseTheSourceNameInErrors) {
  PolygonSoup soup;
  soup.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  soup.polygons = {{0, 1, 5}};
  soup.polygon_lines = {7};
  try {
    build_model(soup, {}, "generated");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("generated:7: vertex index 6 out of range"));
  }
}

// What the builder repairs: each repair leaves a model and a warning naming the file and line.
TEST(BuildModel, RepairsWithAWarning) {
  struct Case {
    const char* text;
    const char* warning;
    size_t faces;
  };
  const Case cases[] = {
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\nf 4 5 3\n",
       "1 duplicate vertices (closer than 1.41e-07 m) welded, the first line 4 onto line 2", 1},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 2 3\n",
       ":4: face repeats a vertex consecutively: the repeat is removed", 1},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nf 1 2 3\nf 1 2 4\n",
       ":6: degenerate face (zero area, collinear vertices): dropped", 1},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 1 3\n",
       ":5: degenerate face (a vertex repeated): dropped", 1},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 1 2\n",
       ":5: degenerate face (fewer than 3 distinct vertices): dropped", 1},
      {"v 0 0 0\nv 1 0 0\nv 1 1 0.01\nv 0 1 0\nf 1 2 3 4\n",
       ":5: non-planar face: a vertex is 0.0025 m from its best-fit plane (tolerance 1.41e-05 m): "
       "split into 2 triangles",
       2},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\n",
       ":6: 1 of 2 connected faces ran against their neighbours (this one first): turned over", 2},
  };
  for (const auto& c : cases) {
    TempObj file(c.text);
    test::LogCapture log;
    const Model model = load_obj(file.path());
    EXPECT_THAT(log.text(), HasSubstr(file.path() + (c.warning[0] == ':' ? "" : ": ") + c.warning))
        << c.text;
    EXPECT_EQ(model.faces.size(), c.faces) << c.text;
  }
}

TEST(BuildModel, InvertedClosedSurfaceIsTurnedOver) {
  TempObj file(inverted_cube());
  test::LogCapture log;
  const Model model = load_obj(file.path());
  EXPECT_THAT(
      log.text(),
      HasSubstr("the closed surface of 6 faces through this one had its normals pointing inwards"));
  ASSERT_EQ(model.faces.size(), 6u);
  for (const auto& face : model.faces) {
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (int i : face.vertices)
      centroid += model.vertices[i] / static_cast<double>(face.vertices.size());
    EXPECT_GT(face.plane.head<3>().dot(centroid - Eigen::Vector3d(0.5, 0.5, 0.5)), 0.4)
        << "normals point outwards";
  }
}

// A box whose top has one corner raised by half a millimetre: the top becomes two triangles at a
// small angle, their diagonal is no feature edge, and the BSP still sees what ray casting sees.
TEST(BuildModel, NonPlanarFaceIsTriangulatedAndVisibilityStillWorks) {
  const std::string text =
      "v -0.05 -0.04 -0.03\nv 0.05 -0.04 -0.03\nv 0.05 0.04 -0.03\nv -0.05 0.04 -0.03\n"
      "v -0.05 -0.04 0.03\nv 0.05 -0.04 0.03\nv 0.05 0.04 0.0305\nv -0.05 0.04 0.03\n"
      "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
  TempObj file(text);
  test::LogCapture log;
  const Model model = load_obj(file.path());
  EXPECT_THAT(log.text(), HasSubstr(file.path() + ":10: non-planar face"));
  EXPECT_EQ(model.faces.size(), 7u);
  EXPECT_EQ(model.edges.size(), 13u);
  EXPECT_EQ(model.trackable_edges().size(), 12u) << "the top's diagonal is not a feature edge";
  const BspTree tree(model);
  std::mt19937 rng(3);
  for (int i = 0; i < 30; ++i) {
    const Eigen::Isometry3d pose = test::random_view(rng, 0.25, 0.5, 0.2);
    const double bsp = total_length(tree.visible_segments(pose, test::default_camera()));
    const double reference = total_length(visible_segments_raycast(model, pose, 1e-4));
    EXPECT_NEAR(bsp, reference, 2e-3) << "view " << i;
    EXPECT_GT(bsp, 0.1);
  }
}

TEST(BuildModel, PlanarityToleranceScalesWithTheModel) {
  // A 10 m plate whose corner is 50 um off its plane: float noise at that size, one face.
  TempObj file("v 0 0 0\nv 10 0 0\nv 10 10 0.00005\nv 0 10 0\nf 1 2 3 4\n");
  EXPECT_EQ(load_obj(file.path()).faces.size(), 1u);
  ObjOptions absolute;
  absolute.planarity_tolerance_relative = 0;
  EXPECT_EQ(load_obj(file.path(), absolute).faces.size(), 2u);
}

// A UV sphere fine enough that no two faces meet at 30 degrees: nothing for the tracker to follow.
TEST(BuildModel, ModelWithoutFeatureEdgeIsRefused) {
  const int slices = 24, stacks = 12;
  std::string text;
  text += "v 0 0 1\n";
  for (int i = 1; i < stacks; ++i)
    for (int j = 0; j < slices; ++j) {
      const double theta = M_PI * i / stacks, phi = 2 * M_PI * j / slices;
      text += "v " + std::to_string(std::sin(theta) * std::cos(phi)) + " " +
              std::to_string(std::sin(theta) * std::sin(phi)) + " " +
              std::to_string(std::cos(theta)) + "\n";
    }
  text += "v 0 0 -1\n";
  auto ring = [&](int i, int j) { return std::to_string(2 + (i - 1) * slices + (j % slices)); };
  const std::string south = std::to_string(2 + (stacks - 1) * slices);
  for (int j = 0; j < slices; ++j) {
    text += "f 1 " + ring(1, j) + " " + ring(1, j + 1) + "\n";
    for (int i = 1; i + 1 < stacks; ++i)
      text += "f " + ring(i, j) + " " + ring(i + 1, j) + " " + ring(i + 1, j + 1) + " " +
              ring(i, j + 1) + "\n";
    text += "f " + ring(stacks - 1, j) + " " + south + " " + ring(stacks - 1, j + 1) + "\n";
  }
  EXPECT_THAT(load_error(text), HasSubstr(": nothing to track: no feature edge"));
}

}  // namespace
}  // namespace vigor::scene
