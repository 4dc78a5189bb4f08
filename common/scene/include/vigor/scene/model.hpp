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
  std::vector<int> vertices;            // outer boundary loop (indices into Model::vertices)
  std::vector<std::vector<int>> holes;  // inner loops (clockwise seen from outside), rare
  Eigen::Vector4d plane = Eigen::Vector4d::Zero();  // (n, d), n unit outward, n.x + d = 0
  // Convex polygons (CCW from outside) that exactly tile the face: what the BSP and the renderer
  // use. For a convex face without holes it is the single loop `vertices`.
  std::vector<std::vector<int>> convex_parts;
  int plane_index = -1;  // into Model::planes: coplanar faces share it
};

struct Edge {
  int a = -1, b = -1;         // vertex indices; left_face runs a->b, right_face runs b->a
  int left_face = -1;         // -1 if boundary (an open model)
  int right_face = -1;        // -1 if boundary
  bool trackable = false;     // feature edge: dihedral angle > threshold, or a boundary edge
  double dihedral_angle = 0;  // angle between the two face normals, radians (0 if boundary)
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

// How a model is built from the polygons of a file, whatever its format.
//
// Tolerances scale with the model: each effective tolerance is max(absolute, relative x the
// diagonal of the bounding box of the vertices the faces use). The absolute value is a floor so
// that a tiny part is not held to sub-micrometre flatness by the rounding of its exporter; the
// relative one keeps a 10 m hull from being "non-planar" by a few micrometres of float noise.
struct ModelOptions {
  // A polygon whose vertices are farther than this from their best-fit plane is split into
  // triangles (with a warning); coplanar neighbours within it are merged (metres / fraction).
  double planarity_tolerance = 1e-5;
  double planarity_tolerance_relative = 1e-5;
  // Vertices closer than this are welded into one (metres / fraction). The relative 1e-7 is a few
  // steps of a float (STL stores floats) and far below any feature of a part.
  double duplicate_vertex_tolerance = 1e-9;
  double duplicate_vertex_tolerance_relative = 1e-7;
  // Neighbouring faces whose normals differ by less than this (and whose planes coincide within
  // the planarity tolerance) are merged into one polygon (radians).
  double coplanar_angle = 1e-4;
  // Edges whose dihedral angle exceeds this are trackable feature edges (radians; paper-like 30
  // deg).
  double feature_angle = 30.0 * 3.14159265358979323846 / 180.0;
  // Faces smaller than this are degenerate and dropped (m^2).
  double min_face_area = 1e-12;
  bool merge_coplanar = true;
  // Faces whose winding disagrees with their neighbours', and closed surfaces whose normals point
  // inwards, are turned over with a warning; false refuses such models instead.
  bool repair_orientation = true;
};
using ObjOptions = ModelOptions;

// The model in `path`, by its extension (case-insensitive): .obj (load_obj), .cao (load_cao),
// .stl (load_stl). Any other extension is refused, naming the supported formats.
Model load_model(const std::string& path, const ModelOptions& options = {});

// Wavefront OBJ: `v x y z [w]`, `f` with v, v/vt, v//vn, v/vt/vn (negative indices allowed), `vt`,
// `vn`, `o`, `g`, `s`, `usemtl`, `mtllib`, comments, `\` continuations. Anything else (`curv`,
// `surf`, `l`, `p`, ...) is an error "<file>:<line>: <what>", as are malformed numbers, NaN/inf and
// indices out of range; what build_model repairs or refuses applies after reading.
Model load_obj(const std::string& path, const ModelOptions& options = {});

// ViSP's .cao, version 1: points, lines, faces from lines, faces from points (attributes such as
// `name=...` ignored), cylinders and circles (not tracked: ignored with a warning), and the header
// `load("relative/part.cao")` of hierarchical models (each file with its own points). Free lines
// (not part of a face) are ignored with a warning. Errors "<file>:<line>: <what>".
Model load_cao(const std::string& path, const ModelOptions& options = {});

// STL, binary (80-byte header, uint32 count, 50 bytes per triangle; the size must be exactly
// 84 + 50 n) or ASCII (`solid` ... `endsolid`). The orientation comes from the vertex order; the
// stored facet normals are only compared with it (a warning if most disagree).
Model load_stl(const std::string& path, const ModelOptions& options = {});

// Polygons as read from a file, before validation. Optional, same sizes when given: `*_lines`,
// the line each vertex / polygon came from, and `*_sources`, the index into `sources` of the file
// it came from (files that include others); without them messages name `where` alone.
struct PolygonSoup {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<int> vertex_lines;
  std::vector<std::vector<int>> polygons;  // 0-based vertex indices, CCW seen from outside
  std::vector<int> polygon_lines;
  std::vector<std::string> sources;
  std::vector<int> vertex_sources;
  std::vector<int> polygon_sources;
};

// The model building shared by the readers, for in-memory polygons; `where` names the source in
// messages ("<where>:<line>: ...").
//
// Repaired, with a spdlog warning: duplicate vertices (welded, one warning with the count);
// repeated consecutive indices (removed: a quad with a repeated vertex is a triangle); degenerate
// polygons, i.e. fewer than 3 distinct vertices, a vertex repeated, or zero area (dropped, naming
// file:line); non-planar polygons (triangulated on their best-fit plane, naming file:line and the
// deviation; truly coplanar triangles are merged again, the others meet at small dihedral angles,
// below feature_angle, so their common edges are not trackable); inconsistent winding (see
// repair_orientation).
// Refused (std::runtime_error "<file>[:<line>]: <what>"): NaN/inf coordinates, an index out of
// range, a self-intersecting polygon, an edge shared by more than two faces, no face left, and a
// model with no trackable edge ("nothing to track: no feature edge").
Model build_model(const PolygonSoup& soup, const ModelOptions& options, const std::string& where);

}  // namespace vigor::scene
