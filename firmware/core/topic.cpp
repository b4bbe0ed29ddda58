#include "core/topic.h"

namespace nnfc::core {

bool TopicBase::register_callback(PublishCallback& cb) {
  if (cb.registered_on_ != nullptr) return cb.registered_on_ == this;
  // Append, so callbacks run in registration order (deterministic module order).
  PublishCallback** tail = &callbacks_;
  while (*tail) tail = &(*tail)->next_callback_;
  *tail = &cb;
  cb.next_callback_ = nullptr;
  cb.registered_on_ = this;
  return true;
}

void TopicBase::unregister_callback(PublishCallback& cb) {
  for (PublishCallback** p = &callbacks_; *p; p = &(*p)->next_callback_) {
    if (*p == &cb) {
      *p = cb.next_callback_;
      cb.next_callback_ = nullptr;
      cb.registered_on_ = nullptr;
      return;
    }
  }
}

void TopicBase::notify() {
  for (PublishCallback* cb = callbacks_; cb; cb = cb->next_callback_) cb->on_publish();
}

}  // namespace nnfc::core
