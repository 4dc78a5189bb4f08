// A strict Wavefront OBJ reader: every error names the file and line.

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vigor/scene/model.hpp>

#include "reader_support.hpp"

namespace vigor::scene {
namespace {

using detail::LineError;
using detail::parse_number;
using detail::split_whitespace;

// OBJ indices are 1-based; negative ones count back from the last element defined so far.
int parse_index(std::string_view token, int defined, const char* what, const LineError& error) {
  int value = 0;
  const char* end = token.data() + token.size();
  auto [ptr, ec] = std::from_chars(token.data(), end, value);
  if (ec != std::errc() || ptr != end)
    error.fail(std::string("expected a ") + what + " index, got '" + std::string(token) + "'");
  const int resolved = value > 0 ? value - 1 : defined + value;
  if (value == 0 || resolved < 0 || resolved >= defined)
    error.fail(std::string(what) + " index " + std::to_string(value) + " out of range (" +
               std::to_string(defined) + " defined so far)");
  return resolved;
}

}  // namespace

Model load_obj(const std::string& path, const ModelOptions& options) {
  std::ifstream file(path);
  if (!file) throw std::runtime_error(path + ": cannot open file");
  PolygonSoup soup;
  int texture_coordinates = 0, normals = 0;
  std::string object_name;
  std::string text, pending;
  int line_number = 0, statement_line = 0;
  while (std::getline(file, text)) {
    ++line_number;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (pending.empty()) statement_line = line_number;
    if (!text.empty() && text.back() == '\\') {  // line continuation
      text.pop_back();
      pending += text + " ";
      continue;
    }
    const std::string statement = pending + text;
    pending.clear();
    const std::string_view view(statement);
    const auto tokens = split_whitespace(view.substr(0, view.find('#')));
    if (tokens.empty()) continue;
    const LineError error(path, statement_line);
    const std::string_view keyword = tokens[0];
    const size_t arguments = tokens.size() - 1;
    if (keyword == "v") {
      // x y z [w] or x y z r g b (vertex colours, ignored).
      if (arguments != 3 && arguments != 4 && arguments != 6)
        error.fail("'v' expects 3 coordinates (optionally w, or r g b), got " +
                   std::to_string(arguments) + " values");
      Eigen::Vector3d p(parse_number(tokens[1], error), parse_number(tokens[2], error),
                        parse_number(tokens[3], error));
      for (size_t i = 4; i <= arguments; ++i) parse_number(tokens[i], error);
      if (arguments == 4) {
        const double w = parse_number(tokens[4], error);
        if (w == 0) error.fail("'v' with w = 0");
        p /= w;
      }
      soup.vertices.push_back(p);
      soup.vertex_lines.push_back(statement_line);
    } else if (keyword == "vt") {
      if (arguments < 1 || arguments > 3) error.fail("'vt' expects 1 to 3 values");
      for (size_t i = 1; i <= arguments; ++i) parse_number(tokens[i], error);
      ++texture_coordinates;
    } else if (keyword == "vn") {
      if (arguments != 3) error.fail("'vn' expects 3 values");
      for (size_t i = 1; i <= arguments; ++i) parse_number(tokens[i], error);
      ++normals;
    } else if (keyword == "f") {
      if (arguments < 3)
        error.fail("'f' needs at least 3 vertices, got " + std::to_string(arguments));
      std::vector<int> polygon;
      for (size_t i = 1; i <= arguments; ++i) {
        // v, v/vt, v//vn or v/vt/vn
        const std::string_view token = tokens[i];
        const size_t slash = token.find('/');
        polygon.push_back(parse_index(token.substr(0, slash),
                                      static_cast<int>(soup.vertices.size()), "vertex", error));
        if (slash == std::string_view::npos) continue;
        const std::string_view rest = token.substr(slash + 1);
        const size_t slash2 = rest.find('/');
        const std::string_view vt = rest.substr(0, slash2);
        if (!vt.empty()) parse_index(vt, texture_coordinates, "texture coordinate", error);
        if (slash2 != std::string_view::npos) {
          const std::string_view vn = rest.substr(slash2 + 1);
          if (vn.empty() || vn.find('/') != std::string_view::npos)
            error.fail("malformed face vertex '" + std::string(token) +
                       "' (expected v, v/vt, v//vn or v/vt/vn)");
          parse_index(vn, normals, "normal", error);
        } else if (vt.empty()) {
          error.fail("malformed face vertex '" + std::string(token) +
                     "' (expected v, v/vt, v//vn or v/vt/vn)");
        }
      }
      soup.polygons.push_back(std::move(polygon));
      soup.polygon_lines.push_back(statement_line);
    } else if (keyword == "o") {
      if (object_name.empty() && arguments > 0) object_name = std::string(tokens[1]);
    } else if (keyword == "g" || keyword == "s" || keyword == "usemtl" || keyword == "mtllib") {
      // grouping, smoothing and materials do not change the geometry
    } else {
      static const char* const kFreeForm[] = {"vp",   "cstype", "deg",  "bmat", "step",
                                              "curv", "curv2",  "surf", "parm", "trim",
                                              "hole", "scrv",   "sp",   "end",  "con"};
      for (const char* word : kFreeForm)
        if (keyword == word)
          error.fail(
              "unsupported statement '" + std::string(keyword) +
              "': free-form curves and surfaces are not supported, export the model as polygons");
      if (keyword == "l" || keyword == "p")
        error.fail("unsupported statement '" + std::string(keyword) +
                   "': the model must be made of faces only");
      error.fail("unsupported statement '" + std::string(keyword) + "'");
    }
  }
  if (!pending.empty()) LineError(path, statement_line).fail("file ends inside a continued line");
  if (soup.polygons.empty()) throw std::runtime_error(path + ": empty model (no faces)");
  Model model = build_model(soup, options, path);
  detail::finish_model(model, path, object_name);
  return model;
}

}  // namespace vigor::scene
