// vigor_plot: PNG figures from a recording (`vigor plot FILE --out DIR`).
#include <spdlog/spdlog.h>

#include <iostream>
#include <vigor/plot_tool/plot_cli.hpp>

int main(int argc, char** argv) {
  spdlog::set_level(spdlog::level::warn);  // the command prints its own report
  return vigor::plot_tool::run_plot_command(argc, argv, std::cout, std::cerr);
}
