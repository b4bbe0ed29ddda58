#include "core/work_queue.h"

namespace nnfc::core {

bool WorkItem::trigger_on(TopicBase& topic) {
  for (auto& t : triggers_) {
    if (t.topic == &topic) return true;
    if (t.topic == nullptr) {
      t.topic = &topic;
      return topic.register_callback(t);
    }
  }
  return false;
}

void WorkItem::stop_triggers() {
  for (auto& t : triggers_) {
    if (t.topic) t.topic->unregister_callback(t);
    t.topic = nullptr;
  }
}

void WorkItem::schedule() {
  if (queued_) return;
  queued_ = true;
  queue_->push(*this);
}

void WorkQueue::push(WorkItem& item) {
  item.next_ = nullptr;
  if (tail_)
    tail_->next_ = &item;
  else
    head_ = &item;
  tail_ = &item;
}

uint32_t WorkQueue::run_pending(uint32_t max_runs) {
  uint32_t n = 0;
  while (head_ && n < max_runs) {
    WorkItem* item = head_;
    head_ = item->next_;
    if (!head_) tail_ = nullptr;
    item->next_ = nullptr;
    item->queued_ = false;  // cleared before run(), so a publish during run() queues it again
    ++item->runs_;
    if (observer_) observer_->before_run(*item);
    item->run();
    if (observer_) observer_->after_run(*item);
    ++n;
  }
  return n;
}

}  // namespace nnfc::core
