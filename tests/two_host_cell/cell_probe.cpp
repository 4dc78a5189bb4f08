// vigor_cell_probe: what one host of a distributed cell hears and when, for the two-host tests
// and the fault experiment. Prints one JSON object per event on stdout, each stamped with this
// host's monotonic clock (`t`, ns): network namespaces share the kernel's monotonic clock, so
// events on the two "hosts" of a test are comparable to the nanosecond. Reads operator commands
// on stdin (one per line) and sends them as `vigor op` would, printing when each was written.
//   stdin:  stop TEXT | clear | arm | disarm | teach | move-to Q1 .. Q6 | quit
//   stdout: {"e":"status",...} {"e":"screw",...} {"e":"joints",...} {"e":"op",...}
//           {"e":"health",...} {"e":"sent",...}
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "vigor/runtime/logging.hpp"
#include "vigor/runtime/participant.hpp"
#include "vigor/runtime/publisher.hpp"
#include "vigor/runtime/subscriber.hpp"
#include "vigor/runtime/time.hpp"

namespace {

using namespace vigor;
using nlohmann::json;

std::mutex out_mutex;
// `t`: when it happened, if not now.
void emit(json j, int64_t t = 0) {
  j["t"] = t != 0 ? t : runtime::monotonic_ns();
  std::lock_guard lock(out_mutex);
  std::cout << j.dump() << '\n' << std::flush;
}

double norm(const std::vector<double>& v, std::size_t n) {
  double s = 0;
  for (std::size_t i = 0; i < std::min(n, v.size()); ++i) s += v[i] * v[i];
  return std::sqrt(s);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Prints, as JSON lines stamped with the monotonic clock, every robot status, "
      "screw, joint state, operator command and chosen health sample this host hears; "
      "sends operator commands read from stdin. For the two-host tests."};
  int domain = 0;
  std::string profiles, health_of = "robot_gateway,pose_servo,edge_tracker";
  int joints_every = 1;
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--dds-profiles", profiles,
                 "Fast DDS XML profiles (default: $VIGOR_DDS_PROFILES)");
  app.add_option("--health-of", health_of, "components whose Health is printed, comma-separated");
  app.add_option("--joints-every", joints_every, "print every Nth joint state")
      ->check(CLI::Range(1, 100000));
  CLI11_PARSE(app, argc, argv);
  runtime::setup_logging("cell_probe", "info");

  std::set<std::string> health_names;
  for (std::stringstream s(health_of); s.good();) {
    std::string n;
    std::getline(s, n, ',');
    if (!n.empty()) health_names.insert(n);
  }
  try {
    runtime::Participant participant(
        runtime::ParticipantOptions{"cell_probe", domain, profiles, "vigor_participant"});
    runtime::Publisher<msg::OperatorCommand> commands(participant, "operator/command",
                                                      runtime::QosKind::kEvent);
    uint64_t joint_count = 0;
    runtime::Subscriber<msg::JointState> joints(
        participant, "robot/joint_state", runtime::QosKind::kState,
        [&](const msg::JointState& m, const runtime::SampleMeta&) {
          if (joint_count++ % static_cast<uint64_t>(joints_every) != 0) return;
          emit({{"e", "joints"},
                {"cycle", m.cycle_index()},
                {"stamp", m.header().stamp_ns()},
                {"q", std::vector<double>(m.position().begin(), m.position().end())},
                {"v", norm(m.velocity(), 6)},
                {"cmd", norm(m.commanded_velocity(), 6)}});
        });
    runtime::Subscriber<msg::VelocityScrew> screws(
        participant, "robot/cmd_screw", runtime::QosKind::kCommand,
        [&](const msg::VelocityScrew& m, const runtime::SampleMeta&) {
          const double speed =
              std::hypot(norm({m.linear()[0], m.linear()[1], m.linear()[2]}, 3),
                         norm({m.angular()[0], m.angular()[1], m.angular()[2]}, 3));
          emit({{"e", "screw"},
                {"seq", m.header().seq()},
                {"stamp", m.header().stamp_ns()},
                {"echo", m.joint_state_stamp_ns()},
                {"speed", speed}});
        },
        std::chrono::milliseconds(1000));
    runtime::Subscriber<msg::RobotStatus> status(
        participant, "robot/status", runtime::QosKind::kLatched,
        [&](const msg::RobotStatus& m, const runtime::SampleMeta&) {
          emit({{"e", "status"},
                {"mode", static_cast<int>(m.mode())},
                {"reason", m.stop_reason().to_string()},
                {"connected", m.controller_connected()}});
        });
    runtime::Subscriber<msg::OperatorCommand> ops(
        participant, "operator/command", runtime::QosKind::kEvent,
        [&](const msg::OperatorCommand& m, const runtime::SampleMeta&) {
          emit({{"e", "op"},
                {"action", static_cast<int>(m.action())},
                {"text", m.text().to_string()},
                {"issuer", m.issuer().to_string()},
                {"seq", m.header().seq()}});
        });
    runtime::Subscriber<msg::Health> health(participant, "health", runtime::QosKind::kLatched,
                                            [&](const msg::Health& m, const runtime::SampleMeta&) {
                                              if (!health_names.count(m.name().to_string())) return;
                                              json stats = json::object();
                                              for (const auto& kv : m.stats())
                                                stats[kv.key().to_string()] = kv.value();
                                              emit({{"e", "health"},
                                                    {"name", m.name().to_string()},
                                                    {"severity", static_cast<int>(m.severity())},
                                                    {"message", m.message().to_string()},
                                                    {"stats", stats}});
                                            });

    const std::map<std::string, msg::OperatorAction> actions = {
        {"stop", msg::OP_STOP},     {"clear", msg::OP_CLEAR}, {"arm", msg::OP_ARM},
        {"disarm", msg::OP_DISARM}, {"teach", msg::OP_TEACH}, {"move-to", msg::OP_MOVE_TO}};
    uint64_t seq = 0;
    std::string line;
    while (std::getline(std::cin, line)) {
      std::istringstream words(line);
      std::string verb;
      words >> verb;
      if (verb.empty()) continue;
      if (verb == "quit") break;
      const auto it = actions.find(verb);
      if (it == actions.end()) {
        spdlog::error(
            "stdin: unknown command '{}' (stop TEXT, clear, arm, disarm, teach, "
            "move-to Q1..Q6, quit)",
            verb);
        continue;
      }
      msg::OperatorCommand c;
      c.header().stamp_ns(runtime::now_ns());
      c.header().seq(++seq);
      c.action(it->second);
      c.issuer("cell_probe");
      std::vector<double> values;
      if (verb == "move-to") {
        for (double q; words >> q;) values.push_back(q);
        if (values.size() != 6) {
          spdlog::error("stdin: move-to needs 6 joint values, got {}", values.size());
          continue;
        }
      } else if (verb == "stop") {
        std::string text;
        std::getline(words >> std::ws, text);
        c.text(text);
      }
      c.values(values);
      // Stamped before the write: a reader on this host may have it before publish() returns.
      const int64_t before = runtime::monotonic_ns();
      commands.publish(c);
      emit({{"e", "sent"}, {"action", static_cast<int>(it->second)}, {"seq", seq}}, before);
    }
  } catch (const std::exception& e) {
    spdlog::error("cell_probe: {}", e.what());
    return 1;
  }
  return 0;
}
