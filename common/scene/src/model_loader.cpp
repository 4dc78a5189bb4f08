// One entry point for the model files a component is given, whatever their format.

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <stdexcept>
#include <vigor/scene/model.hpp>

#include "reader_support.hpp"

namespace vigor::scene {

namespace detail {

void finish_model(Model& model, const std::string& path, const std::string& name) {
  model.source_path = path;
  model.name = name.empty() ? file_stem(path) : name;
  spdlog::info("{}: model '{}': {} faces, {} planes, {} edges ({} trackable)", path, model.name,
               model.faces.size(), model.planes.size(), model.edges.size(),
               model.trackable_edges().size());
}

}  // namespace detail

Model load_model(const std::string& path, const ModelOptions& options) {
  const size_t slash = path.find_last_of("/\\");
  const size_t dot = path.find_last_of('.');
  std::string extension;
  if (dot != std::string::npos && (slash == std::string::npos || dot > slash))
    extension = path.substr(dot + 1);
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == "obj") return load_obj(path, options);
  if (extension == "cao") return load_cao(path, options);
  if (extension == "stl") return load_stl(path, options);
  throw std::runtime_error(
      path + ": unsupported model format" +
      (extension.empty() ? std::string(" (no extension)") : " '." + extension + "'") +
      ": supported are Wavefront .obj, ViSP .cao and STL .stl (binary or ASCII)");
}

}  // namespace vigor::scene
