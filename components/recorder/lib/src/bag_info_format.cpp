#include <cstdio>
#include <ctime>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vigor/recorder/bag.hpp>
#include <vigor/recorder/record_metadata.hpp>

namespace vigor::recorder {
namespace {

constexpr int kLabelWidth = 19;  // "Topic information: " as in ros2 bag info

std::string label(const std::string& name) {
  std::string text = name + ":";
  text.resize(kLabelWidth, ' ');
  return text;
}

std::string fixed(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

std::string compression_label(const std::string& compression) {
  return compression.empty() ? "none" : compression;
}

// "0", or "5: camera/eye/image 3, robot/status 2" (topics with a non-zero count).
std::string count_summary(const std::map<std::string, std::uint64_t>& counts) {
  std::uint64_t total = 0;
  std::string topics;
  for (const auto& [topic, n] : counts) {
    if (n == 0) continue;
    total += n;
    topics += (topics.empty() ? "" : ", ") + topic + " " + std::to_string(n);
  }
  return total == 0 ? "0" : std::to_string(total) + ": " + topics;
}

bool is_loss_report(const mcap::Metadata& m) {
  return m.name == kLostSamplesMetadata || m.name == kDroppedSamplesMetadata;
}

}  // namespace

std::string format_bytes(double bytes) {
  static const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB"};
  int unit = 0;
  while (bytes >= 1024.0 && unit < 4) {
    bytes /= 1024.0;
    ++unit;
  }
  return unit == 0 ? fixed(bytes, 0) + " B" : fixed(bytes, 1) + " " + units[unit];
}

std::string format_time(mcap::Timestamp ns) {
  const std::time_t seconds = static_cast<std::time_t>(ns / 1'000'000'000ull);
  const unsigned long long fraction = ns % 1'000'000'000ull;
  std::tm utc{};
  ::gmtime_r(&seconds, &utc);
  char date[64];
  std::strftime(date, sizeof date, "%b %e %Y %H:%M:%S", &utc);
  char text[160];
  std::snprintf(text, sizeof text, "%s.%09llu UTC (%lld.%09llu)", date, fraction,
                static_cast<long long>(seconds), fraction);
  return text;
}

std::string format_bag_info(const mcap::FileInfo& info, bool verbose) {
  std::ostringstream out;
  out << label("Files") << info.path.string() << "\n";
  out << label("Bag size") << format_bytes(static_cast<double>(info.file_size)) << "\n";
  out << label("Storage id") << "mcap (profile: " << (info.profile.empty() ? "none" : info.profile)
      << ", library: " << info.library << ")\n";
  if (info.indexed) {
    out << label("Index") << "summary present\n";
  } else if (info.truncated) {
    out << label("Index") << "none: recording not closed, readable up to byte "
        << info.readable_bytes << " of " << info.file_size
        << " (run `vigor bag recover IN OUT` to rebuild the index)\n";
  } else {
    out << label("Index") << "none (file read by a linear scan)\n";
  }
  out << label("Duration") << fixed(info.duration_seconds(), 3) << "s\n";
  if (info.message_count > 0) {
    out << label("Start") << format_time(info.start_time) << "\n";
    out << label("End") << format_time(info.end_time) << "\n";
  }
  out << label("Messages") << info.message_count << "\n";
  out << label("Chunks") << info.chunk_count << "\n";
  bool first = true;
  for (const mcap::CompressionStats& c : info.compression) {
    const double ratio = c.uncompressed_bytes > 0
                             ? 100.0 * static_cast<double>(c.compressed_bytes) /
                                   static_cast<double>(c.uncompressed_bytes)
                             : 0.0;
    out << (first ? label("Compression") : std::string(kLabelWidth, ' '))
        << compression_label(c.compression) << ": " << c.chunk_count << " chunks, "
        << format_bytes(static_cast<double>(c.uncompressed_bytes)) << " -> "
        << format_bytes(static_cast<double>(c.compressed_bytes)) << " ("
        << (ratio > 0.0 && ratio < 0.1 ? std::string("<0.1") : fixed(ratio, 1)) << " %)\n";
    first = false;
  }
  if (info.compression.empty()) out << label("Compression") << "-\n";
  // The compressed size per topic is only shown when a single compression makes it meaningful.
  const std::string compression =
      info.compression.size() == 1 ? compression_label(info.compression[0].compression) : "";
  first = true;
  for (const mcap::ChannelSummary& c : info.channels) {
    out << (first ? label("Topic information") : std::string(kLabelWidth, ' '))
        << "Topic: " << c.topic << " | Type: " << (c.schema_name.empty() ? "-" : c.schema_name)
        << " | Count: " << c.message_count << " | Frequency: " << fixed(c.frequency_hz, 1)
        << " Hz | Size: " << format_bytes(static_cast<double>(c.uncompressed_bytes));
    if (!compression.empty() && compression != "none") {
      out << " (" << compression << " ~" << format_bytes(c.compressed_bytes) << ")";
    }
    out << " | Serialization Format: " << c.message_encoding << "\n";
    if (verbose) {
      out << std::string(kLabelWidth + 2, ' ') << "channel id " << c.id << ", schema encoding "
          << (c.schema_encoding.empty() ? "-" : c.schema_encoding) << "\n";
      for (const auto& [key, value] : c.metadata) {
        out << std::string(kLabelWidth + 2, ' ') << key << ": " << value << "\n";
      }
    }
    first = false;
  }
  if (info.channels.empty()) out << label("Topic information") << "-\n";
  // The recorder's own loss report (MCAP Metadata written when it closed the file).
  const auto lost = counts_from_metadata(info.metadata, kLostSamplesMetadata);
  const auto dropped = counts_from_metadata(info.metadata, kDroppedSamplesMetadata);
  if (lost) {
    out << label("Lost samples") << count_summary(*lost) << " (sequence gaps or DDS losses)\n";
  } else {
    out << label("Lost samples") << "- (no loss report in the file)\n";
  }
  if (dropped) {
    out << label("Dropped samples") << count_summary(*dropped) << " (the disk fell behind)\n";
  }
  first = true;
  for (const mcap::Metadata& m : info.metadata) {
    if (is_loss_report(m)) continue;
    std::string pairs;
    for (const auto& [key, value] : m.metadata) {
      pairs += (pairs.empty() ? "" : ", ") + key + "=" + value;
    }
    out << (first ? label("Metadata") : std::string(kLabelWidth, ' ')) << m.name << ": " << pairs
        << "\n";
    first = false;
  }
  first = true;
  for (const std::string& problem : info.problems) {
    out << (first ? label("Problems") : std::string(kLabelWidth, ' ')) << problem << "\n";
    first = false;
  }
  return out.str();
}

std::string bag_info_json(const mcap::FileInfo& info) {
  nlohmann::json j;
  j["path"] = info.path.string();
  j["file_size"] = info.file_size;
  j["profile"] = info.profile;
  j["library"] = info.library;
  j["indexed"] = info.indexed;
  j["truncated"] = info.truncated;
  j["readable_bytes"] = info.readable_bytes;
  j["duration_s"] = info.duration_seconds();
  j["start_ns"] = info.start_time;
  j["end_ns"] = info.end_time;
  j["message_count"] = info.message_count;
  j["chunk_count"] = info.chunk_count;
  j["compression"] = nlohmann::json::array();
  for (const auto& c : info.compression) {
    j["compression"].push_back({{"compression", compression_label(c.compression)},
                                {"chunks", c.chunk_count},
                                {"compressed_bytes", c.compressed_bytes},
                                {"uncompressed_bytes", c.uncompressed_bytes}});
  }
  const auto lost = counts_from_metadata(info.metadata, kLostSamplesMetadata);
  const auto dropped = counts_from_metadata(info.metadata, kDroppedSamplesMetadata);
  j["lost_samples"] = lost ? nlohmann::json(*lost) : nlohmann::json();
  j["dropped_samples"] = dropped ? nlohmann::json(*dropped) : nlohmann::json();
  j["metadata"] = nlohmann::json::array();
  for (const auto& m : info.metadata) {
    j["metadata"].push_back({{"name", m.name}, {"metadata", m.metadata}});
  }
  j["topics"] = nlohmann::json::array();
  for (const auto& c : info.channels) {
    j["topics"].push_back({{"topic", c.topic},
                           {"channel_id", c.id},
                           {"type", c.schema_name},
                           {"schema_encoding", c.schema_encoding},
                           {"message_encoding", c.message_encoding},
                           {"count", c.message_count},
                           {"frequency_hz", c.frequency_hz},
                           {"first_ns", c.first_log_time},
                           {"last_ns", c.last_log_time},
                           {"uncompressed_bytes", c.uncompressed_bytes},
                           {"compressed_bytes_estimate", c.compressed_bytes},
                           {"metadata", c.metadata}});
  }
  j["problems"] = info.problems;
  return j.dump();
}

std::string format_recover_report(const mcap::RecoverReport& report,
                                  const std::filesystem::path& in,
                                  const std::filesystem::path& out) {
  std::ostringstream text;
  text << "Recovered " << report.messages << " messages on " << report.channels << " channels from "
       << in.string() << " into " << out.string() << "\n";
  text << "  input:  " << format_bytes(static_cast<double>(report.input_size)) << ", "
       << report.input_chunks << " chunks, "
       << (report.input_had_summary
               ? "had a summary"
               : (report.input_was_truncated ? "truncated (no summary)" : "no summary"))
       << ", readable up to byte " << report.input_readable_bytes << "\n";
  text << "  output: " << format_bytes(static_cast<double>(report.output_size)) << ", indexed\n";
  for (const std::string& problem : report.problems) text << "  note: " << problem << "\n";
  return text.str();
}

}  // namespace vigor::recorder
