// Our CRC-32 (carry-less multiplication, slicing-by-8 for the tail) against zlib's crc32_z, on a
// camera frame and on a full chunk: the figure that keeps ours (docs/results.md).
#include <benchmark/benchmark.h>
#include <zlib.h>

#include <cstdint>
#include <random>
#include <vector>
#include <vigor/mcap/crc32.hpp>

namespace {

std::vector<std::uint8_t> random_bytes(std::size_t n) {
  std::vector<std::uint8_t> bytes(n);
  std::mt19937 rng(1);
  for (auto& b : bytes) b = static_cast<std::uint8_t>(rng());
  return bytes;
}

void BM_Crc32Ours(benchmark::State& state) {
  const auto bytes = random_bytes(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(vigor::mcap::crc32(bytes));
  state.SetBytesProcessed(state.iterations() * state.range(0));
}

void BM_Crc32Zlib(benchmark::State& state) {
  const auto bytes = random_bytes(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(::crc32_z(0, bytes.data(), bytes.size()));
  state.SetBytesProcessed(state.iterations() * state.range(0));
}

// 640x480 Mono8, and the writer's default chunk of 4 MiB.
BENCHMARK(BM_Crc32Ours)->Arg(640 * 480)->Arg(4 << 20);
BENCHMARK(BM_Crc32Zlib)->Arg(640 * 480)->Arg(4 << 20);

}  // namespace

BENCHMARK_MAIN();
