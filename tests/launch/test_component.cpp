// A minimal component for the launcher and runtime tests: heartbeats, and optionally ends
// itself after `exit_after_s` with `exit_code`.
#include <cstdlib>

#include "vigor/runtime/component.hpp"

namespace {

struct TestConfig {
  double exit_after_s = 0;
  int exit_code = 0;
  void declare(vigor::runtime::Parameters& p) {
    p.declare("exit_after_s", exit_after_s, 0.0, "End after this many seconds (0: run until stopped)",
              {0.0, 3600.0});
    p.declare("exit_code", exit_code, 0, "Exit code when ending by itself", {0, 255});
  }
};

class TestComponent {
 public:
  TestComponent(vigor::runtime::Context& ctx, const TestConfig& config) {
    if (config.exit_after_s > 0) {
      ctx.every(std::chrono::duration_cast<std::chrono::nanoseconds>(
                    std::chrono::duration<double>(config.exit_after_s)),
                [code = config.exit_code] { std::_Exit(code); });
    }
  }
};

}  // namespace

int main(int argc, char** argv) {
  return vigor::runtime::component_main<TestComponent, TestConfig>(
      argc, argv, "test_component", "Test component: heartbeats, optionally ends by itself.");
}
