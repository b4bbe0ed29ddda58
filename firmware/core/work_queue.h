// Modules run as work items (as PX4's callback work items): a publish on a trigger topic queues the
// item, and the board drains the queue in FIFO order. A module thus never runs inside another module's
// publish(), and the order of runs is deterministic (trigger order, then registration order).
#pragma once
#include <stdint.h>

#include "core/topic.h"

namespace nnfc::core {

class WorkQueue;

class WorkItem {
 public:
  static constexpr int kMaxTriggers = 4;

  // Runs once per dequeue, however many trigger publishes queued it meanwhile.
  virtual void run() = 0;

  // Adds `topic` as a trigger (publish -> schedule()). False when all kMaxTriggers slots are used.
  bool trigger_on(TopicBase& topic);
  void stop_triggers();
  // Queues the item unless it is already queued.
  void schedule();
  bool queued() const { return queued_; }
  uint32_t run_count() const { return runs_; }

 protected:
  explicit WorkItem(WorkQueue& queue) : queue_(&queue) {
    for (auto& t : triggers_) t.owner = this;
  }
  ~WorkItem() = default;

 private:
  friend class WorkQueue;
  struct Trigger final : PublishCallback {
    WorkItem* owner = nullptr;
    TopicBase* topic = nullptr;
    void on_publish() override { owner->schedule(); }
  };
  WorkQueue* queue_;
  WorkItem* next_ = nullptr;
  bool queued_ = false;
  uint32_t runs_ = 0;
  Trigger triggers_[kMaxTriggers];
};

// Told of every run (a board's per-module instruction or time count); called around run().
class RunObserver {
 public:
  virtual void before_run(const WorkItem& item) = 0;
  virtual void after_run(const WorkItem& item) = 0;

 protected:
  ~RunObserver() = default;
};

class WorkQueue {
 public:
  void set_observer(RunObserver* observer) { observer_ = observer; }
  // Runs queued items until the queue is empty or `max_runs` items ran (a guard against two modules
  // triggering each other forever). Returns how many ran.
  uint32_t run_pending(uint32_t max_runs = 1000);
  bool empty() const { return head_ == nullptr; }

 private:
  friend class WorkItem;
  void push(WorkItem& item);
  WorkItem* head_ = nullptr;
  WorkItem* tail_ = nullptr;
  RunObserver* observer_ = nullptr;
};

}  // namespace nnfc::core
