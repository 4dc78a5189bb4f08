#include "vigor/recorder/lockstep.hpp"

#include "vigor/idl_reflect/field_path.hpp"
#include "vigor/idl_reflect/schema.hpp"

namespace vigor::recorder {

struct SequenceField::Impl {
  idl_reflect::Schema schema;
  idl_reflect::FieldPath path;

  Impl(idl_reflect::Schema s, const std::string& type_name, const std::string& field)
      : schema(std::move(s)), path(idl_reflect::FieldPath::compile(schema.at(type_name), field)) {}
};

SequenceField::SequenceField(const std::string& type_name, std::string_view idl_text,
                             const std::string& path)
    : impl_(std::make_unique<Impl>(idl_reflect::Schema::parse(idl_text, type_name), type_name, path)) {}
SequenceField::~SequenceField() = default;
SequenceField::SequenceField(SequenceField&&) noexcept = default;
SequenceField& SequenceField::operator=(SequenceField&&) noexcept = default;

std::optional<std::uint64_t> SequenceField::read(std::span<const std::uint8_t> payload) const {
  try {
    const auto value = idl_reflect::extract(impl_->path, payload);
    if (!value.is_number_unsigned() && !value.is_number_integer()) return std::nullopt;
    return value.get<std::uint64_t>();
  } catch (const idl_reflect::DecodeError&) {
    return std::nullopt;
  }
}

std::optional<std::string> image_sequence_path(const std::string& type_name) {
  if (type_name == "vigor::msg::Image") return "header.seq";
  if (type_name == "vigor::msg::ImageFrame") return "seq";
  return std::nullopt;
}

void AnswerBoard::answered(std::uint64_t image_seq) {
  {
    std::lock_guard lock(mutex_);
    answered_.insert(image_seq);
  }
  changed_.notify_all();
}

void AnswerBoard::forget(std::uint64_t image_seq) {
  std::lock_guard lock(mutex_);
  answered_.erase(image_seq);
}

void AnswerBoard::clear() {
  std::lock_guard lock(mutex_);
  answered_.clear();
}

bool AnswerBoard::wait_for(std::uint64_t image_seq, std::chrono::nanoseconds timeout,
                           const std::function<bool()>& stop) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  std::unique_lock lock(mutex_);
  for (;;) {
    if (answered_.contains(image_seq)) return true;
    const auto now = std::chrono::steady_clock::now();
    if (now >= until || (stop && stop())) return false;
    changed_.wait_until(lock, std::min(until, now + std::chrono::milliseconds(100)));
  }
}

}  // namespace vigor::recorder
