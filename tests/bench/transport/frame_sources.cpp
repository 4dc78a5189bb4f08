#include "frame_sources.hpp"

#include <cstring>

#include "pattern.hpp"
#include "vigor/runtime/publisher.hpp"
#include "vigor/runtime/time.hpp"

namespace vigor::bench {

using namespace vigor::runtime;

namespace {

// CDR encapsulation header in front of every serialized payload.
constexpr size_t kEncapsulation = 4;

class ScrewSource : public FrameSource {
 public:
  ScrewSource(const CaseSpec& spec, Participant& participant)
      : pub_(participant, spec.data_topic(), QosKind::kCommand) {
    msg_.header().frame_id("camera");
    msg_.linear({0.01, -0.02, 0.03});
    msg_.angular({-0.1, 0.2, -0.3});
  }
  SendTiming send(uint64_t seq) override {
    msg_.header().seq(seq);
    msg_.header().stamp_ns(now_ns());
    SendTiming t;
    t.write_start_ns = monotonic_ns();
    t.ok = pub_.publish(msg_);
    t.write_end_ns = monotonic_ns();
    return t;
  }
  int matched() const override { return pub_.matched(); }
  size_t payload_bytes() const override { return sample_bytes(); }
  size_t sample_bytes() const override {
    return vigor::msg::VelocityScrew::getCdrSerializedSize(msg_) + kEncapsulation;
  }

 private:
  Publisher<vigor::msg::VelocityScrew> pub_;
  vigor::msg::VelocityScrew msg_;
};

// The camera's path on one host: the pixels are written straight into a loaned sample of the
// shared pool, and the write only hands its slot to the readers.
class LoanedFrameSource : public FrameSource {
 public:
  LoanedFrameSource(const CaseSpec& spec, Participant& participant)
      : spec_(spec), pub_(participant, spec.data_topic(), QosKind::kImageFrame) {}
  SendTiming send(uint64_t seq) override {
    SendTiming t;
    const int64_t loan_start = monotonic_ns();
    vigor::msg::ImageFrame* frame = pub_.loan();
    t.loan_ns = monotonic_ns() - loan_start;
    if (!frame) {
      t.write_start_ns = t.write_end_ns = monotonic_ns();
      return t;
    }
    // The loan is not initialised: every field is written.
    frame->stamp_ns(now_ns());
    frame->seq(seq);
    std::memset(frame->frame_id().data(), 0, frame->frame_id().size());
    std::strncpy(frame->frame_id().data(), "camera", frame->frame_id().size() - 1);
    frame->width(spec_.width);
    frame->height(spec_.height);
    std::memset(frame->encoding().data(), 0, frame->encoding().size());
    std::strncpy(frame->encoding().data(), "mono8", frame->encoding().size() - 1);
    frame->is_bigendian(0);
    frame->step(spec_.width);
    frame->data_size(static_cast<uint32_t>(spec_.image_bytes()));
    fill_pixels(frame->data().data(), spec_.image_bytes(), seq);
    t.write_start_ns = monotonic_ns();
    t.ok = pub_.publish_loan(frame);
    t.write_end_ns = monotonic_ns();
    if (!t.ok) pub_.discard_loan(frame);
    return t;
  }
  int matched() const override { return pub_.matched(); }
  size_t payload_bytes() const override { return spec_.image_bytes(); }
  size_t sample_bytes() const override { return sizeof(vigor::msg::ImageFrame); }

 private:
  CaseSpec spec_;
  Publisher<vigor::msg::ImageFrame> pub_;
};

// The path between hosts and into recordings: only the used bytes, serialized by the write.
class CompactImageSource : public FrameSource {
 public:
  CompactImageSource(const CaseSpec& spec, Participant& participant)
      : spec_(spec), pub_(participant, spec.data_topic(), QosKind::kImage) {
    msg_.header().frame_id("camera");
    msg_.width(spec.width);
    msg_.height(spec.height);
    msg_.encoding("mono8");
    msg_.step(spec.width);
    msg_.data().resize(spec.image_bytes());
  }
  SendTiming send(uint64_t seq) override {
    msg_.header().seq(seq);
    msg_.header().stamp_ns(now_ns());
    fill_pixels(msg_.data().data(), msg_.data().size(), seq);
    SendTiming t;
    t.write_start_ns = monotonic_ns();
    t.ok = pub_.publish(msg_);
    t.write_end_ns = monotonic_ns();
    return t;
  }
  int matched() const override { return pub_.matched(); }
  size_t payload_bytes() const override { return spec_.image_bytes(); }
  size_t sample_bytes() const override {
    return vigor::msg::Image::getCdrSerializedSize(msg_) + kEncapsulation;
  }

 private:
  CaseSpec spec_;
  Publisher<vigor::msg::Image> pub_;
  vigor::msg::Image msg_;
};

}  // namespace

std::unique_ptr<FrameSource> make_frame_source(const CaseSpec& spec, Participant& participant) {
  switch (spec.payload) {
    case Payload::kVelocityScrew:
      return std::make_unique<ScrewSource>(spec, participant);
    case Payload::kImageFrame:
      return std::make_unique<LoanedFrameSource>(spec, participant);
    case Payload::kImage:
      return std::make_unique<CompactImageSource>(spec, participant);
  }
  return nullptr;
}

}  // namespace vigor::bench
