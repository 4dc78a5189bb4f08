#pragma once
#include <fastdds/dds/core/LoanableSequence.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <atomic>
#include <functional>
#include <memory>
#include <type_traits>

#include "vigor/runtime/msg_types.hpp"
#include "vigor/runtime/participant.hpp"
#include "vigor/runtime/qos.hpp"

namespace vigor::runtime {

struct SampleMeta {
  int64_t source_timestamp_ns = 0;     // writer's clock when written
  int64_t reception_timestamp_ns = 0;  // our clock when received
  uint64_t writer_sequence = 0;        // RTPS sequence number
  // Loaned (plain) samples only: false once the writer has reused the slot, i.e. what the
  // handler read may be torn. Call it after reading and before trusting the result.
  std::function<bool()> still_valid = [] { return true; };
};

// A typed DataReader; `handler` runs on a Fast DDS thread for every valid sample (take loop on
// valid_data). Plain types are taken by loan (zero copy) and the handler's reference is valid
// only during the call; the sample is checked for being overwritten afterwards and the handler
// is told nothing more: a best-effort frame overwritten while read is counted in `torn()`.
template <class Msg>
class Subscriber : private eprosima::fastdds::dds::DataReaderListener {
 public:
  using Handler = std::function<void(const Msg&, const SampleMeta&)>;

  Subscriber(Participant& participant, const std::string& topic_name, QosKind kind,
             Handler handler, std::chrono::milliseconds deadline = {})
      : participant_(participant),
        topic_name_(topic_name),
        handler_(std::move(handler)),
        input_(participant.inputs().input(topic_name)) {
    using Support = typename TypeSupportOf<Msg>::type;
    auto* topic = participant.topic(topic_name, eprosima::fastdds::dds::TypeSupport(new Support()));
    if constexpr (!kLoaned) sample_ = std::make_unique<Msg>();
    reader_ = participant.subscriber()->create_datareader(
        topic, reader_qos(kind, deadline), this, eprosima::fastdds::dds::StatusMask::all());
    if (!reader_) {
      throw DdsError("cannot create a reader on '" + topic_name + "' with QoS " + to_string(kind));
    }
  }
  ~Subscriber() override {
    reader_->set_listener(nullptr);
    participant_.subscriber()->delete_datareader(reader_);
  }
  Subscriber(const Subscriber&) = delete;
  Subscriber& operator=(const Subscriber&) = delete;

  int matched() const { return matched_.load(); }
  uint64_t received() const { return received_.load(); }
  uint64_t deadline_missed() const { return deadline_missed_.load(); }
  uint64_t torn() const { return torn_.load(); }
  const std::string& topic_name() const { return topic_name_; }
  eprosima::fastdds::dds::DataReader* dds() const { return reader_; }

 private:
  // A 10 MB plain frame never lives on a stack or in a copy: it is read where the writer put it.
  static constexpr bool kLoaned = std::is_same_v<Msg, vigor::msg::ImageFrame>;

  static SampleMeta meta_of(const eprosima::fastdds::dds::SampleInfo& info) {
    SampleMeta m;
    m.source_timestamp_ns = info.source_timestamp.to_ns();
    m.reception_timestamp_ns = info.reception_timestamp.to_ns();
    m.writer_sequence = info.sample_identity.sequence_number().to64long();
    return m;
  }

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    using eprosima::fastrtps::types::ReturnCode_t;
    if constexpr (kLoaned) {
      eprosima::fastdds::dds::LoanableSequence<Msg> data;
      eprosima::fastdds::dds::SampleInfoSeq infos;
      while (reader->take(data, infos) == ReturnCode_t::RETCODE_OK) {
        for (eprosima::fastdds::dds::LoanableCollection::size_type i = 0; i < infos.length();
             ++i) {
          if (!infos[i].valid_data) continue;
          ++received_;
          input_.heard();
          SampleMeta meta = meta_of(infos[i]);
          meta.still_valid = [&, i] { return reader->is_sample_valid(&data[i], &infos[i]); };
          handler_(data[i], meta);
          if (!reader->is_sample_valid(&data[i], &infos[i])) ++torn_;
        }
        reader->return_loan(data, infos);
      }
    } else {
      eprosima::fastdds::dds::SampleInfo info;
      while (reader->take_next_sample(sample_.get(), &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        ++received_;
        input_.heard();
        handler_(*sample_, meta_of(info));
      }
    }
  }
  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& s) override {
    matched_ = s.current_count;
  }
  void on_requested_deadline_missed(eprosima::fastdds::dds::DataReader*,
                                    const eprosima::fastdds::dds::RequestedDeadlineMissedStatus&)
      override {
    ++deadline_missed_;
  }

  Participant& participant_;
  std::string topic_name_;
  Handler handler_;
  InputLog::Input& input_;
  std::unique_ptr<Msg> sample_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  std::atomic<int> matched_{0};
  std::atomic<uint64_t> received_{0};
  std::atomic<uint64_t> deadline_missed_{0};
  std::atomic<uint64_t> torn_{0};
};

}  // namespace vigor::runtime
