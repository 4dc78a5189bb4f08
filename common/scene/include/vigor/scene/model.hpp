#pragma once
// A polyhedral CAD model as the tracker sees it (paper §2.3.1): planar polygon faces, the distinct
// planes they lie on, and the edges between faces, of which the feature edges are "trackable".
//
// Conventions: object frame, metres. A face's vertices run counter-clockwise seen from outside
// (from the side its normal points to). plane = (n, d) with |n| = 1 and n.x + d = 0 on the face.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace vigor::scene {

struct Face {
  std::vector<int> vertices;                // outer boundary loop (indices into Model::vertices)
  std::vector<std::vector<int>> holes;      // inner loops (clockwise seen from outside), rare
  Eigen::Vector4d plane = Eigen::Vector4d::Zero();  // (n, d), n unit outward, n.x + d = 0
  // Convex polygons (CCW from outside) that exactly tile the face: what the BSP and the renderer
  // use. For a convex face without holes it is the single loop `vertices`.
  std::vector<std::vector<int>> convex_parts;
  int plane_index = -1;                     // into Model::planes: coplanar faces share it
};

struct Edge {
  int a = -1, b = -1;            // vertex indices; left_face runs a->b, right_face runs b->a
  int left_face = -1;            // -1 if boundary (an open model)
  int right_face = -1;           // -1 if boundary
  bool trackable = false;        // feature edge: dihedral angle > threshold, or a boundary edge
  double dihedral_angle = 0;     // angle between the two face normals, radians (0 if boundary)
};

// A distinct geometric plane of the model (paper: "the ship part contains 12 planes").
struct Plane {
  Eigen::Vector4d equation = Eigen::Vector4d::Zero();  // (n, d) of its first face
  std::vector<int> faces;                              // faces on it (either orientation)
};

class Model {
 public:
  std::string name;
  std::string source_path;
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Face> faces;
  std::vector<Edge> edges;
  std::vector<Plane> planes;

  Eigen::AlignedBox3d bounding_box() const;
  // Edges whose `trackable` flag is set (indices into edges).
  std::vector<int> trackable_edges() const;
  double face_area(int face) const;

  // Writes ViSP's .cao format (V1: 3D points + faces from 3D points). Throws std::runtime_error
  // naming the path if it cannot write.
  void export_cao(const std::string& path) const;
};

struct ObjOptions {
  // A face whose vertices are farther than this from their best-fit plane is rejected (metres).
  double planarity_tolerance = 1e-5;
  // Two vertices closer than this are "the same coordinates twice": rejected (metres).
  double duplicate_vertex_tolerance = 1e-9;
  // Neighbouring faces whose normals differ by less than this (and whose planes coincide within
  // planarity_tolerance) are merged into one polygon (radians).
  double coplanar_angle = 1e-4;
  // Edges whose dihedral angle exceeds this are trackable feature edges (radians; paper-like 30 deg).
  double feature_angle = 30.0 * 3.14159265358979323846 / 180.0;
  // Faces smaller than this are degenerate (m^2).
  double min_face_area = 1e-12;
  bool merge_coplanar = true;
};

// Strict Wavefront OBJ reader: `v x y z [w]`, `f` with v, v/vt, v//vn, v/vt/vn (negative indices
// allowed), `vt`, `vn`, `o`, `g`, `s`, `usemtl`, `mtllib`, comments. Anything else (`curv`, `surf`,
// `l`, `p`, ...) is an error. Throws std::runtime_error "<file>:<line>: <what>" on: unsupported
// statement, malformed number, NaN/inf, index out of range, duplicate vertex, degenerate face
// (repeated vertex, collinear vertices, zero area), non-planar face; "<file>: empty model" if no face.
Model load_obj(const std::string& path, const ObjOptions& options = {});

// Polygons as read from a file, before validation; `*_lines` (optional, same sizes) give the line
// each vertex / polygon came from, for error messages.
struct PolygonSoup {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<int> vertex_lines;
  std::vector<std::vector<int>> polygons;  // 0-based vertex indices, CCW seen from outside
  std::vector<int> polygon_lines;
};

// The model building of load_obj (validation, coplanar merging, planes, edges) for in-memory
// polygons; `where` names the source in error messages ("<where>:<line>: ...").
Model build_model(const PolygonSoup& soup, const ObjOptions& options, const std::string& where);

}  // namespace vigor::scene
