// ViSP's .cao model format (version 1), as vpMbTracker::loadCAOModel reads it: the faces become
// polygons for build_model; what the tracker cannot follow (free lines, cylinders, circles) is
// reported and left out.

#include <spdlog/spdlog.h>

#include <charconv>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>
#include <vigor/scene/model.hpp>

#include "reader_support.hpp"

namespace vigor::scene {
namespace {

using detail::LineError;
using detail::split_whitespace;

// Hierarchical models of a few levels are common; deeper nesting is a mistake.
constexpr int kMaxIncludeDepth = 16;

// A .cao file as its records: the lines left after removing comments and blank lines.
class CaoRecords {
 public:
  explicit CaoRecords(const std::string& path) : path_(path) {
    std::ifstream file(path, std::ios::binary);
    if (!file) throw std::runtime_error(path + ": cannot open file");
    std::string text;
    int number = 0;
    while (std::getline(file, text)) {
      ++number;
      if (!text.empty() && text.back() == '\r') text.pop_back();
      text = text.substr(0, text.find('#'));
      if (split_whitespace(text).empty()) continue;
      texts_.push_back(std::move(text));
      lines_.push_back(number);
    }
    last_line_ = number;
  }

  bool at_end() const { return next_ >= texts_.size(); }
  std::string_view peek() const { return texts_[next_]; }
  // The next record, or an error naming the section that is missing.
  std::vector<std::string_view> next(const std::string& wanted) {
    if (at_end()) LineError(path_, last_line_).fail("file ends where " + wanted + " was expected");
    line_ = lines_[next_];
    return split_whitespace(texts_[next_++]);
  }
  // The line and text of the record last returned by next().
  int line() const { return line_; }
  std::string_view text() const { return texts_[next_ - 1]; }
  LineError error() const { return LineError(path_, line_); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::vector<std::string> texts_;
  std::vector<int> lines_;
  size_t next_ = 0;
  int line_ = 0, last_line_ = 0;
};

long parse_integer(std::string_view token, const LineError& error, const std::string& what) {
  long value = 0;
  const char* end = token.data() + token.size();
  auto [ptr, ec] = std::from_chars(token.data(), end, value);
  if (ec != std::errc() || ptr != end || value < 0)
    error.fail("expected " + what + " (a non-negative integer), got '" + std::string(token) + "'");
  return value;
}

// The values of a record, before ViSP's optional attributes (`name=...`, `useLod=true`): from the
// first token holding '=' the rest of the line is attributes, which the tracker does not use.
std::vector<std::string_view> values_of(const std::vector<std::string_view>& tokens) {
  std::vector<std::string_view> values;
  for (const auto& t : tokens) {
    if (t.find('=') != std::string_view::npos) break;
    values.push_back(t);
  }
  return values;
}

void expect_count(const std::vector<std::string_view>& values, size_t wanted,
                  const LineError& error, const std::string& what) {
  if (values.size() < wanted)
    error.fail("too few numbers: " + what + " needs " + std::to_string(wanted) + ", got " +
               std::to_string(values.size()));
  if (values.size() > wanted)
    error.fail("too many numbers: " + what + " needs " + std::to_string(wanted) + ", got " +
               std::to_string(values.size()) + " (unexpected '" + std::string(values[wanted]) +
               "')");
}

long read_count(CaoRecords& records, const std::string& section) {
  const auto tokens = records.next("the number of " + section);
  if (tokens.size() != 1)
    records.error().fail("expected the number of " + section + " alone on its line, got '" +
                         std::string(tokens[0]) + " " + std::string(tokens[1]) + "'");
  return parse_integer(tokens[0], records.error(), "the number of " + section);
}

int parse_index(std::string_view token, long count, const LineError& error, const char* what) {
  const long value = parse_integer(token, error, std::string("a ") + what + " index");
  if (value >= count)
    error.fail(std::string(what) + " index " + std::to_string(value) + " out of range (0.." +
               std::to_string(count - 1) + ")");
  return static_cast<int>(value);
}

// The loop of points of a face given by its lines, chained by their shared points; the lines may
// be given either way round but in order around the face.
std::vector<int> chain_lines(const std::vector<std::pair<int, int>>& lines,
                             const std::vector<int>& face, const LineError& error) {
  auto [a, b] = lines[face[0]];
  const auto [c, d] = lines[face[1]];
  if (a == c || a == d) std::swap(a, b);
  if (b != c && b != d)
    error.fail("lines " + std::to_string(face[0]) + " and " + std::to_string(face[1]) +
               " share no point");
  std::vector<int> loop = {a, b};
  for (size_t i = 1; i < face.size(); ++i) {
    const auto [p, q] = lines[face[i]];
    const int end = loop.back();
    if (p != end && q != end)
      error.fail("line " + std::to_string(face[i]) + " does not continue from point " +
                 std::to_string(end) + " (the lines of a face must be given in order around it)");
    loop.push_back(p == end ? q : p);
  }
  if (loop.back() != loop.front())
    error.fail("the lines of this face do not close: they end at point " +
               std::to_string(loop.back()) + " and start at point " + std::to_string(loop.front()));
  loop.pop_back();
  return loop;
}

struct Reader {
  PolygonSoup& soup;
  std::vector<std::string> open_files;  // the include chain, to refuse cycles
  int ignored_shapes = 0;

  void read(const std::string& path, int depth) {
    CaoRecords records(path);
    open_files.push_back(std::filesystem::weakly_canonical(path).string());
    const int source = static_cast<int>(soup.sources.size());
    soup.sources.push_back(path);

    const auto version = records.next("the version 'V1'");
    if (version[0] == "V2")
      records.error().fail("V2 not supported (only version V1 of the .cao format is)");
    if (version[0] != "V1" || version.size() != 1)
      records.error().fail("expected the version 'V1' as the first line, got '" +
                           std::string(version[0]) + "'");

    while (!records.at_end() && split_whitespace(records.peek())[0].substr(0, 4) == "load") {
      records.next("load(...)");
      include(records, path, depth);
    }

    const long points = read_count(records, "3D points");
    const int offset = static_cast<int>(soup.vertices.size());
    for (long i = 0; i < points; ++i) {
      const auto values = values_of(records.next("3D point " + std::to_string(i)));
      const LineError error = records.error();
      expect_count(values, 3, error, "a 3D point (x y z)");
      soup.vertices.emplace_back(detail::parse_number(values[0], error),
                                 detail::parse_number(values[1], error),
                                 detail::parse_number(values[2], error));
      soup.vertex_lines.push_back(records.line());
      soup.vertex_sources.push_back(source);
    }

    const long line_count = read_count(records, "3D lines");
    std::vector<std::pair<int, int>> lines;
    std::vector<int> line_lines;
    for (long i = 0; i < line_count; ++i) {
      const auto values = values_of(records.next("3D line " + std::to_string(i)));
      const LineError error = records.error();
      expect_count(values, 2, error, "a 3D line (two point indices)");
      lines.emplace_back(parse_index(values[0], points, error, "point"),
                         parse_index(values[1], points, error, "point"));
      line_lines.push_back(records.line());
    }
    std::vector<bool> line_used(lines.size(), false);

    const long faces_from_lines = read_count(records, "faces from 3D lines");
    for (long i = 0; i < faces_from_lines; ++i) {
      const auto values = values_of(records.next("face from 3D lines " + std::to_string(i)));
      const LineError error = records.error();
      const long n = parse_integer(values[0], error, "the number of lines of the face");
      if (n < 3) error.fail("a face needs at least 3 lines, got " + std::to_string(n));
      expect_count(values, static_cast<size_t>(n) + 1, error,
                   "a face of " + std::to_string(n) + " lines");
      std::vector<int> face;
      for (long k = 1; k <= n; ++k) {
        face.push_back(parse_index(values[k], static_cast<long>(lines.size()), error, "line"));
        line_used[face.back()] = true;
      }
      add_polygon(chain_lines(lines, face, error), offset, records.line(), source);
    }

    const long faces_from_points = read_count(records, "faces from 3D points");
    for (long i = 0; i < faces_from_points; ++i) {
      const auto values = values_of(records.next("face from 3D points " + std::to_string(i)));
      const LineError error = records.error();
      const long n = parse_integer(values[0], error, "the number of points of the face");
      if (n < 3) error.fail("a face needs at least 3 points, got " + std::to_string(n));
      expect_count(values, static_cast<size_t>(n) + 1, error,
                   "a face of " + std::to_string(n) + " points");
      std::vector<int> face;
      for (long k = 1; k <= n; ++k) face.push_back(parse_index(values[k], points, error, "point"));
      add_polygon(face, offset, records.line(), source);
    }

    // Files older than the cylinders and circles end here, as ViSP allows.
    if (!records.at_end())
      read_shapes(records, points, "3D cylinders", "cylinder", "ppr");  // axis p1 p2, radius
    if (!records.at_end())
      read_shapes(records, points, "3D circles", "circle",
                  "rppp");  // radius, centre, p1 p2 in its plane
    if (!records.at_end()) {
      records.next("");
      spdlog::warn("{}:{}: data after the last section (circles) ignored", path, records.line());
    }

    std::string free_lines;
    int free_count = 0;
    for (size_t i = 0; i < lines.size(); ++i)
      if (!line_used[i] && ++free_count <= 10)
        free_lines += (free_lines.empty() ? "" : ", ") + std::to_string(line_lines[i]);
    if (free_count > 0)
      spdlog::warn(
          "{}: {} free 3D line{} (not part of a face) ignored: only faces' edges are tracked "
          "(line{} {}{})",
          path, free_count, free_count > 1 ? "s" : "", free_count > 1 ? "s" : "", free_lines,
          free_count > 10 ? ", ..." : "");
    open_files.pop_back();
  }

  // A section of shapes the tracker does not follow: checked, then reported and left out.
  // `layout` has one letter per value of a record: 'p' a point index, 'r' a number (radius).
  void read_shapes(CaoRecords& records, long points, const std::string& section,
                   const std::string& shape, const std::string& layout) {
    const long count = read_count(records, section);
    for (long i = 0; i < count; ++i) {
      const auto values = values_of(records.next(shape + " " + std::to_string(i)));
      const LineError error = records.error();
      expect_count(values, layout.size(), error, "a " + shape);
      for (size_t k = 0; k < layout.size(); ++k) {
        if (layout[k] == 'p') {
          parse_index(values[k], points, error, "point");
        } else {
          detail::parse_number(values[k], error);
        }
      }
      spdlog::warn("{}{} not supported, ignored", error.prefix(), shape);
      ++ignored_shapes;
    }
  }

  void include(const CaoRecords& records, const std::string& path, int depth) {
    const LineError error = records.error();
    std::string_view text = records.text();
    text.remove_prefix(text.find_first_not_of(" \t"));
    const size_t open = text.find('('), close = text.rfind(')');
    if (open == std::string_view::npos || close == std::string_view::npos || close < open ||
        text.substr(4, open - 4).find_first_not_of(" \t") != std::string_view::npos)
      error.fail("expected load(\"relative/path.cao\"), got '" + std::string(text) + "'");
    std::string_view name = text.substr(open + 1, close - open - 1);
    while (!name.empty() && (name.front() == ' ' || name.front() == '"')) name.remove_prefix(1);
    while (!name.empty() && (name.back() == ' ' || name.back() == '"')) name.remove_suffix(1);
    if (name.empty()) error.fail("load() names no file");
    const std::filesystem::path included =
        std::filesystem::path(path).parent_path() / std::string(name);
    if (depth + 1 > kMaxIncludeDepth)
      error.fail("load(\"" + std::string(name) + "\"): models nested deeper than " +
                 std::to_string(kMaxIncludeDepth) + " levels");
    if (!std::ifstream(included))
      error.fail("load(\"" + std::string(name) + "\"): cannot read " + included.string());
    const std::string canonical = std::filesystem::weakly_canonical(included).string();
    for (const auto& open_file : open_files)
      if (open_file == canonical)
        error.fail("load(\"" + std::string(name) + "\"): include cycle, " + included.string() +
                   " is already being loaded");
    read(included.string(), depth + 1);
  }

  void add_polygon(const std::vector<int>& face, int offset, int line, int source) {
    std::vector<int> polygon;
    for (int i : face) polygon.push_back(offset + i);
    soup.polygons.push_back(std::move(polygon));
    soup.polygon_lines.push_back(line);
    soup.polygon_sources.push_back(source);
  }
};

}  // namespace

Model load_cao(const std::string& path, const ModelOptions& options) {
  PolygonSoup soup;
  Reader reader{soup, {}};
  reader.read(path, 0);
  if (soup.polygons.empty())
    throw std::runtime_error(path + ": no faces" +
                             (reader.ignored_shapes > 0
                                  ? ": only " + std::to_string(reader.ignored_shapes) +
                                        " cylinders or circles, which are not supported"
                                  : std::string()));
  Model model = build_model(soup, options, path);
  detail::finish_model(model, path, "");
  return model;
}

}  // namespace vigor::scene
