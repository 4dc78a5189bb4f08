#pragma once
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <spdlog/spdlog.h>

#include "vigor/runtime/msg_types.hpp"
#include "vigor/runtime/participant.hpp"
#include "vigor/runtime/qos.hpp"

namespace vigor::runtime {

// A typed DataWriter on `topic` with the QoS of `kind`.
template <class Msg>
class Publisher {
 public:
  Publisher(Participant& participant, const std::string& topic_name, QosKind kind,
            std::chrono::milliseconds deadline = {})
      : participant_(participant), topic_name_(topic_name) {
    using Support = typename TypeSupportOf<Msg>::type;
    auto* topic = participant.topic(topic_name, eprosima::fastdds::dds::TypeSupport(new Support()));
    writer_ = participant.publisher()->create_datawriter(topic, writer_qos(kind, deadline));
    if (!writer_) {
      throw DdsError("cannot create a writer on '" + topic_name + "' with QoS " + to_string(kind));
    }
  }
  ~Publisher() { participant_.publisher()->delete_datawriter(writer_); }
  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;

  bool publish(const Msg& msg) {
    const bool ok = writer_->write(const_cast<Msg*>(&msg));
    if (!ok) spdlog::warn("write on '{}' failed", topic_name_);
    return ok;
  }

  // Plain types only (ImageFrame): a sample in the shared pool, filled in place, then published
  // with publish_loan or given back with discard_loan. nullptr if no slot is free.
  Msg* loan() {
    void* sample = nullptr;
    if (writer_->loan_sample(sample) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      return nullptr;
    }
    return static_cast<Msg*>(sample);
  }
  bool publish_loan(Msg* sample) { return writer_->write(sample); }
  void discard_loan(Msg* sample) {
    void* s = sample;
    writer_->discard_loan(s);
  }

  int matched() const {
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
  }
  // Reliable writers: true once every matched reader acknowledged what was written, false on
  // timeout (a reader learns of a writer it has not matched yet from a heartbeat, and only then
  // asks for what it missed).
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) {
    const auto ms = timeout.count();
    const eprosima::fastrtps::Duration_t t(static_cast<int32_t>(ms / 1000),
                                           static_cast<uint32_t>((ms % 1000) * 1000000));
    return writer_->wait_for_acknowledgments(t) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }
  const std::string& topic_name() const { return topic_name_; }
  eprosima::fastdds::dds::DataWriter* dds() const { return writer_; }

 private:
  Participant& participant_;
  std::string topic_name_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

}  // namespace vigor::runtime
