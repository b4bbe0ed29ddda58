// Typed topics with static storage (the middleware, as PX4's uORB without the broker):
//  - Topic<T> holds the latest value inside itself (no heap); publish() copies it in, bumps a generation
//    counter and notifies the callbacks registered on the topic (a WorkItem schedules its module).
//  - Subscription<T> copies the latest value out and remembers the generation it saw, so a subscriber
//    can tell "changed since I last looked" and how many publications it missed, without ambiguity.
// Single execution context (the board's loop or one interrupt level): no locks.
#pragma once
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "core/msg_format.h"

namespace nnfc::core {

// Notified synchronously inside publish(). Keep on_publish() short: a WorkItem only queues itself.
class PublishCallback {
 public:
  virtual void on_publish() = 0;

 protected:
  ~PublishCallback() = default;

 private:
  friend class TopicBase;
  PublishCallback* next_callback_ = nullptr;
  const class TopicBase* registered_on_ = nullptr;
};

// The type-erased part: what a logger or an inspector needs (format, raw bytes, generation).
class TopicBase {
 public:
  const MessageFormat& format() const { return *format_; }
  const char* name() const { return format_->name; }
  // 0 until the first publish; then incremented by each publish (wraps after 2^32, which at 1 kHz is 49 days).
  uint32_t generation() const { return generation_; }
  bool published() const { return generation_ != 0; }
  const void* raw() const { return data_; }
  size_t size() const { return format_->struct_size; }

  // Registers `cb` to be called on every publish. A callback lives on one topic at most; false otherwise.
  bool register_callback(PublishCallback& cb);
  void unregister_callback(PublishCallback& cb);

 protected:
  TopicBase(const MessageFormat& format, void* data) : format_(&format), data_(data) {}
  ~TopicBase() = default;
  void notify();

  const MessageFormat* format_;
  void* data_;
  uint32_t generation_ = 0;
  PublishCallback* callbacks_ = nullptr;
};

template <class T>
class Topic final : public TopicBase {
 public:
  Topic() : TopicBase(format_of<T>(), &value_) {}
  Topic(const Topic&) = delete;
  Topic& operator=(const Topic&) = delete;

  void publish(const T& v) {
    memcpy(&value_, &v, sizeof(T));
    ++generation_;
    if (generation_ == 0) generation_ = 1;  // 0 means "never published"
    notify();
  }
  // Latest value (all zeros before the first publish).
  const T& latest() const { return value_; }

 private:
  T value_{};
};

template <class T>
class Subscription {
 public:
  Subscription() = default;
  explicit Subscription(const Topic<T>& topic) : topic_(&topic) {}
  void subscribe(const Topic<T>& topic) {
    topic_ = &topic;
    seen_ = 0;
  }
  bool valid() const { return topic_ != nullptr; }

  // True when the topic was published since this subscription last copied it.
  bool updated() const { return topic_ && topic_->generation() != seen_; }
  // Copies the latest value if updated(); returns whether it did.
  bool update(T& out) {
    if (!updated()) return false;
    copy(out);
    return true;
  }
  // Always copies the latest value (zeros if never published) and marks it seen; false if never published.
  bool copy(T& out) {
    if (!topic_) return false;
    memcpy(&out, &topic_->latest(), sizeof(T));
    uint32_t g = topic_->generation();
    lost_ += (seen_ != 0 && g - seen_ > 1) ? g - seen_ - 1 : 0;
    seen_ = g;
    return g != 0;
  }
  // Publications that happened between two copies and were never seen by this subscriber.
  uint32_t lost() const { return lost_; }
  uint32_t seen_generation() const { return seen_; }

 private:
  const Topic<T>* topic_ = nullptr;
  uint32_t seen_ = 0;
  uint32_t lost_ = 0;
};

}  // namespace nnfc::core
