#pragma once
// Named joint positions the operator stores from the robot's current state and moves back to
// (`vigor op store-position NAME`, `vigor op move-to NAME`), kept in a small YAML file:
//   positions:
//     ready: [0, -0.4, -1.9, 0, -0.8, 0]   # rad, joints 1..6
#include <array>
#include <map>
#include <string>

namespace vigor::operator_tool {

using JointPosition = std::array<double, 6>;

class StoredPositions {
 public:
  // A missing file is an empty set; a malformed one throws naming the file and line.
  static StoredPositions load(const std::string& path);
  // Written to a temporary file and renamed over the old one, so a crash leaves either file.
  void save(const std::string& path) const;

  void set(const std::string& name, const JointPosition& q);  // throws on a bad name or value
  const JointPosition& get(const std::string& name) const;    // throws naming the known ones
  const std::map<std::string, JointPosition>& all() const { return positions_; }

 private:
  std::map<std::string, JointPosition> positions_;
};

// Where positions are kept unless --positions says: $VIGOR_POSITIONS_FILE, else
// $VIGOR_RUN_DIR/positions.yaml, else ./vigor_positions.yaml.
std::string default_positions_file();

}  // namespace vigor::operator_tool
