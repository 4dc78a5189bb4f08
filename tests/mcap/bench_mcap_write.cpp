// Experiment: McapWriter throughput for camera-sized messages. Prints one JSON object per
// configuration: compression, content, message size, MB/s of message payload written (wall
// clock, chunks fsync'ed as in a recording), the same per CPU second (stable on a loaded
// machine), and the compression ratio.
//
// Usage: vigor_bench_mcap_write [--dir DIR] [--messages N] [--size BYTES] [--no-sync]

#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <vector>
#include <vigor/mcap/writer.hpp>

namespace {

double cpu_seconds() {
  rusage usage{};
  ::getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

// A 640-wide Mono8 scene: smooth shading plus sensor noise of a few grey levels, drifting from
// frame to frame (real images compress about this well; noise alone does not compress).
std::vector<std::uint8_t> camera_frame(std::size_t size, std::uint32_t frame, std::mt19937& rng,
                                       int noise_amplitude) {
  std::vector<std::uint8_t> data(size);
  std::uniform_int_distribution<int> noise(-noise_amplitude, noise_amplitude);
  const std::size_t width = 640;
  for (std::size_t i = 0; i < size; ++i) {
    const std::size_t x = i % width;
    const std::size_t y = i / width;
    const int shade = static_cast<int>((x + y + frame) / 4 % 200) + 20;
    data[i] = static_cast<std::uint8_t>(shade + noise(rng));
  }
  return data;
}

std::vector<std::uint8_t> random_bytes(std::size_t size, std::mt19937& rng) {
  std::vector<std::uint8_t> data(size);
  for (auto& b : data) b = static_cast<std::uint8_t>(rng());
  return data;
}

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path dir = std::filesystem::temp_directory_path();
  std::uint32_t messages = 600;
  std::size_t size = 640 * 480;
  bool sync = true;
  for (int i = 1; i < argc; ++i) {
    const bool has_value = i + 1 < argc;
    if (std::strcmp(argv[i], "--no-sync") == 0) sync = false;
    if (has_value && std::strcmp(argv[i], "--dir") == 0) dir = argv[++i];
    if (has_value && std::strcmp(argv[i], "--messages") == 0) messages = std::stoul(argv[++i]);
    if (has_value && std::strcmp(argv[i], "--size") == 0) size = std::stoul(argv[++i]);
  }
  std::mt19937 rng(42);
  // A pool of prepared frames so that generating content is not timed.
  std::map<std::string, std::vector<std::vector<std::uint8_t>>> frames;
  for (std::uint32_t f = 0; f < 16; ++f) {
    frames["camera"].push_back(camera_frame(size, f, rng, 2));
    frames["smooth"].push_back(camera_frame(size, f, rng, 0));
    frames["noise"].push_back(random_bytes(size, rng));
  }
  struct Config {
    vigor::mcap::Compression compression;
    int level;
    const char* content;
  };
  const Config configs[] = {
      {vigor::mcap::Compression::kNone, 0, "camera"},
      {vigor::mcap::Compression::kZstd, 1, "camera"},
      {vigor::mcap::Compression::kLz4, 0, "camera"},
      {vigor::mcap::Compression::kZstd, 1, "smooth"},
      {vigor::mcap::Compression::kLz4, 0, "smooth"},
      {vigor::mcap::Compression::kZstd, 1, "noise"},
      {vigor::mcap::Compression::kLz4, 0, "noise"},
  };
  for (const Config& config : configs) {
    const auto path = dir / "vigor_bench_mcap_write.mcap";
    const auto& pool = frames.at(config.content);
    vigor::mcap::WriterOptions options;
    options.sync_on_chunk_close = sync;
    options.compression = config.compression;
    options.compression_level = config.level;
    const double cpu0 = cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    {
      vigor::mcap::McapWriter writer(path, options);
      const auto channel = writer.add_channel("/camera/image", "cdr", 0);
      for (std::uint32_t i = 0; i < messages; ++i) {
        const vigor::mcap::Timestamp t = 1'000'000'000ull + i * 10'000'000ull;
        writer.write(vigor::mcap::Message{channel, i, t, t, pool[i % pool.size()]});
      }
      writer.close();
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu = cpu_seconds() - cpu0;
    const double payload_mb = static_cast<double>(messages) * static_cast<double>(size) / 1e6;
    const double file_mb = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
    std::printf(
        "{\"compression\":\"%s\",\"level\":%d,\"content\":\"%s\",\"message_bytes\":%zu,"
        "\"messages\":%u,\"sync\":%s,\"MBps_written\":%.1f,\"MBps_per_cpu_s\":%.1f,\"cpu_s\":%.3f,"
        "\"wall_s\":%.3f,"
        "\"file_MB\":%.1f,\"ratio\":%.3f}\n",
        config.compression == vigor::mcap::Compression::kNone
            ? "none"
            : std::string(vigor::mcap::compression_name(config.compression)).c_str(),
        config.level, config.content, size, messages, sync ? "true" : "false", payload_mb / wall,
        payload_mb / cpu, cpu, wall, file_mb, file_mb / payload_mb);
    std::filesystem::remove(path);
  }
  return 0;
}
