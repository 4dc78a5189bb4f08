#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <ostream>
#include <vigor/mcap/compression.hpp>
#include <vigor/mcap/reader.hpp>
#include <vigor/mcap/recover.hpp>
#include <vigor/recorder/bag.hpp>

namespace vigor::recorder {

int run_bag_command(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  CLI::App app("Inspect and repair VIGOR-DDS recordings (MCAP files)", "vigor_bag");
  app.require_subcommand(1);

  CLI::App* info = app.add_subcommand("info",
                                      "Show duration, start, end, size, topics and "
                                      "compression of a recording");
  std::string info_file;
  bool verify = false;
  bool json = false;
  bool scan = false;
  bool verbose = false;
  info->add_option("FILE", info_file, "MCAP file")->required();
  info->add_flag("--verify", verify, "Read every chunk and check every CRC (exit 1 on problems)");
  info->add_flag("--json", json, "Print one JSON object instead of text");
  info->add_flag("--scan", scan, "Ignore the summary: scan the data section");
  info->add_flag("-v,--verbose", verbose, "Also show channel metadata (QoS) and ids");

  CLI::App* recover = app.add_subcommand(
      "recover", "Rebuild a valid, indexed file from a truncated or damaged recording");
  std::string in_file;
  std::string out_file;
  std::string compression;
  bool force = false;
  recover->add_option("IN", in_file, "Damaged MCAP file")->required();
  recover->add_option("OUT", out_file, "Repaired MCAP file to write")->required();
  recover->add_option("--compression", compression, "zstd, lz4 or none (default: as IN)")
      ->check(CLI::IsMember({"zstd", "lz4", "none"}));
  recover->add_flag("-f,--force", force, "Overwrite OUT if it exists");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e, out, err) == 0 ? 0 : 2;  // --help is a "parse error" that succeeds
  }

  try {
    if (info->parsed()) {
      mcap::ReaderOptions options;
      options.force_scan = scan;
      options.on_corrupt_chunk = mcap::CorruptChunkPolicy::kSkip;
      mcap::McapReader reader(info_file, options);
      if (verify) reader.verify();
      const mcap::FileInfo file_info = reader.info();
      out << (json ? bag_info_json(file_info) + "\n" : format_bag_info(file_info, verbose));
      if (verify) {
        const auto problems = reader.problems();
        if (!json) out << (problems.empty() ? "Verify:            OK, every CRC matches\n" : "");
        return problems.empty() ? 0 : 1;
      }
      return 0;
    }
    if (recover->parsed()) {
      if (std::filesystem::exists(out_file) && !force) {
        err << "vigor_bag recover: " << out_file << " exists (use --force to overwrite)\n";
        return 1;
      }
      mcap::RecoverOptions options;
      if (!compression.empty()) options.compression = mcap::parse_compression(compression);
      const mcap::RecoverReport report = mcap::recover(in_file, out_file, options);
      out << format_recover_report(report, in_file, out_file);
      return 0;
    }
  } catch (const std::exception& e) {
    err << "vigor_bag: error: " << e.what() << "\n";
    return 1;
  }
  return 2;
}

}  // namespace vigor::recorder
