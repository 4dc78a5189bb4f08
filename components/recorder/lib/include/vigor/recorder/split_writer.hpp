#pragma once
// The recorder's file side (no DDS): one McapWriter at a time, rotated to a new file when the
// current one passes --split-size or --split-duration. Every topic registered so far is
// registered again in each new file, so every file is self-contained.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>
#include <vigor/mcap/writer.hpp>

namespace vigor::recorder {

struct TopicSpec {
  std::string topic;
  std::string type_name;
  std::string schema_text;  // self-contained IDL; empty: the channel has no schema
  mcap::KeyValueMap metadata;
};

struct SplitOptions {
  std::uint64_t max_bytes = 0;               // 0: no size split
  std::chrono::nanoseconds max_duration{0};  // 0: no time split
};

class SplitWriter {
 public:
  // Without splitting the file is `path`; with it, `<stem>_0<ext>`, `<stem>_1<ext>`, ...
  SplitWriter(std::filesystem::path path, SplitOptions split, mcap::WriterOptions writer);
  ~SplitWriter();

  // Called (with this writer's lock held) just before each file is closed; the records it returns
  // are written into that file. For the recorder's loss report.
  void set_close_metadata(std::function<std::vector<mcap::Metadata>()> provider);

  // Registers a topic in the current file (and in every later one); returns its key.
  std::size_t add_topic(TopicSpec spec);
  // Throws mcap::WriteError (the file stays valid up to its last chunk, see McapWriter).
  void write(std::size_t topic_key, mcap::Timestamp log_time, mcap::Timestamp publish_time,
             std::uint32_t sequence, mcap::ByteView data);
  // Closes a chunk older than `max_age`, rotates a file older than max_duration.
  void tick(std::chrono::nanoseconds max_age);
  void close();

  std::vector<std::filesystem::path> files() const;
  std::uint64_t bytes_written() const;  // over every file
  std::uint64_t messages_written() const;

 private:
  void open_next_locked();
  void rotate_if_due_locked();
  void close_current_locked();

  std::filesystem::path base_;
  SplitOptions split_;
  mcap::WriterOptions writer_options_;
  mutable std::mutex mutex_;
  std::function<std::vector<mcap::Metadata>()> close_metadata_;
  std::vector<TopicSpec> topics_;
  std::vector<std::uint16_t> channel_of_topic_;  // in the current file
  std::unique_ptr<mcap::McapWriter> writer_;
  std::chrono::steady_clock::time_point opened_at_;
  std::vector<std::filesystem::path> files_;
  std::uint64_t bytes_in_closed_files_ = 0;
  std::uint64_t messages_in_closed_files_ = 0;
};

}  // namespace vigor::recorder
