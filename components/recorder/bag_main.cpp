// vigor_bag: inspect and repair MCAP recordings (`vigor bag info FILE`, `vigor bag recover IN
// OUT`).
#include <spdlog/spdlog.h>

#include <iostream>
#include <vigor/recorder/bag.hpp>

int main(int argc, char** argv) {
  spdlog::set_level(spdlog::level::warn);  // the command prints its own report
  return vigor::recorder::run_bag_command(argc, argv, std::cout, std::cerr);
}
