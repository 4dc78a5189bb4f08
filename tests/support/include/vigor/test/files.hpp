#pragma once
// Small files a test writes to check what a loader says about them, and the message of what a
// call throws.
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

namespace vigor::test {

// `text` in a file `name` of the temporary directory; its path.
inline std::string write_temp_file(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(path) << text;
  return path;
}

// What `f` throws (its what()), "" when it throws nothing.
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace vigor::test
