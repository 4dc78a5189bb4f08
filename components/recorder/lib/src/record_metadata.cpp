#include "vigor/recorder/record_metadata.hpp"

#include <charconv>
#include <stdexcept>

namespace vigor::recorder {

std::vector<mcap::Metadata> loss_metadata(const std::vector<TopicLoss>& topics) {
  mcap::Metadata lost{kLostSamplesMetadata, {}};
  mcap::Metadata dropped{kDroppedSamplesMetadata, {}};
  for (const auto& t : topics) {
    lost.metadata[t.topic] = std::to_string(t.lost);
    dropped.metadata[t.topic] = std::to_string(t.dropped);
  }
  return {lost, dropped};
}

std::optional<std::map<std::string, std::uint64_t>> counts_from_metadata(
    const std::vector<mcap::Metadata>& metadata, const std::string& name) {
  std::optional<std::map<std::string, std::uint64_t>> out;
  for (const auto& m : metadata) {
    if (m.name != name) continue;
    out.emplace();  // the last record of that name wins (a later one is more complete)
    for (const auto& [topic, text] : m.metadata) {
      std::uint64_t n = 0;
      const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), n);
      if (ec != std::errc() || end != text.data() + text.size()) {
        throw std::runtime_error("metadata '" + name + "', key '" + topic + "': '" + text +
                                 "' is not a count");
      }
      (*out)[topic] = n;
    }
  }
  return out;
}

}  // namespace vigor::recorder
