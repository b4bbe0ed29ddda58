// Middleware semantics: latest-value copies, change detection by generation, lost updates, callbacks on
// publish, work-queue scheduling, message format tables, and no heap use on any of these paths.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <string>
#include <set>

#include "core/topic.h"
#include "core/work_queue.h"
#include "msg/topics.h"

// Count every heap allocation in this test program.
static std::atomic<long> g_allocations{0};
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace nnfc {
namespace {

using msg::vehicle_attitude_s;

TEST(Topic, LatestCopyAndGenerations) {
  core::Topic<vehicle_attitude_s> topic;
  core::Subscription<vehicle_attitude_s> sub(topic);
  vehicle_attitude_s out{};
  EXPECT_FALSE(topic.published());
  EXPECT_FALSE(sub.updated());
  EXPECT_FALSE(sub.update(out));
  EXPECT_FALSE(sub.copy(out));  // never published: zeros, false

  vehicle_attitude_s a{};
  a.timestamp = 10;
  a.q[0] = 1.f;
  topic.publish(a);
  EXPECT_EQ(topic.generation(), 1u);
  EXPECT_TRUE(sub.updated());
  ASSERT_TRUE(sub.update(out));
  EXPECT_EQ(out.timestamp, 10u);
  EXPECT_FALSE(sub.updated());
  EXPECT_FALSE(sub.update(out));  // nothing new

  // Two publishes before the subscriber looks: it sees the latest, and knows it missed one.
  a.timestamp = 11;
  topic.publish(a);
  a.timestamp = 12;
  topic.publish(a);
  ASSERT_TRUE(sub.update(out));
  EXPECT_EQ(out.timestamp, 12u);
  EXPECT_EQ(sub.lost(), 1u);
  EXPECT_EQ(sub.seen_generation(), 3u);

  // Same value published again still counts as an update (no ambiguity between "same" and "new").
  topic.publish(a);
  EXPECT_TRUE(sub.updated());
}

TEST(Topic, SubscribersAreIndependent) {
  core::Topic<vehicle_attitude_s> topic;
  core::Subscription<vehicle_attitude_s> s1(topic), s2(topic);
  vehicle_attitude_s a{}, out{};
  topic.publish(a);
  EXPECT_TRUE(s1.update(out));
  EXPECT_TRUE(s2.updated());
  EXPECT_FALSE(s1.updated());
}

struct CountingCallback final : core::PublishCallback {
  int calls = 0;
  std::string* log = nullptr;
  char tag = '?';
  void on_publish() override {
    ++calls;
    if (log) *log += tag;
  }
};

TEST(Topic, CallbacksRunOnPublishInRegistrationOrder) {
  core::Topic<vehicle_attitude_s> topic;
  std::string log;
  CountingCallback a, b;
  a.log = b.log = &log;
  a.tag = 'a', b.tag = 'b';
  EXPECT_TRUE(topic.register_callback(a));
  EXPECT_TRUE(topic.register_callback(b));
  EXPECT_TRUE(topic.register_callback(a));  // already on this topic: no second registration
  core::Topic<vehicle_attitude_s> other;
  EXPECT_FALSE(other.register_callback(a));  // a callback lives on one topic
  vehicle_attitude_s v{};
  topic.publish(v);
  topic.publish(v);
  EXPECT_EQ(log, "abab");
  topic.unregister_callback(a);
  topic.publish(v);
  EXPECT_EQ(log, "ababb");
  EXPECT_EQ(a.calls, 2);
}

struct Recorder final : core::WorkItem {
  Recorder(core::WorkQueue& q, std::string& log, char tag) : core::WorkItem(q), log_(log), tag_(tag) {}
  void run() override {
    log_ += tag_;
    if (republish) republish();
  }
  std::function<void()> republish;
  std::string& log_;
  char tag_;
};

TEST(WorkQueue, PublishSchedulesOnceAndRunsInFifoOrder) {
  core::WorkQueue q;
  msg::Topics t;
  std::string log;
  Recorder r1(q, log, '1'), r2(q, log, '2');
  ASSERT_TRUE(r1.trigger_on(t.vehicle_angular_velocity));
  ASSERT_TRUE(r2.trigger_on(t.vehicle_angular_velocity));
  ASSERT_TRUE(r2.trigger_on(t.vehicle_command));
  msg::vehicle_angular_velocity_s w{};
  t.vehicle_angular_velocity.publish(w);
  t.vehicle_angular_velocity.publish(w);  // already queued: still one run each
  EXPECT_TRUE(r1.queued());
  EXPECT_EQ(log, "");  // nothing runs inside publish()
  EXPECT_EQ(q.run_pending(), 2u);
  EXPECT_EQ(log, "12");
  msg::vehicle_command_s c{};
  t.vehicle_command.publish(c);
  q.run_pending();
  EXPECT_EQ(log, "122");
  EXPECT_TRUE(q.empty());
}

TEST(WorkQueue, PublishDuringRunQueuesTheNextModule) {
  core::WorkQueue q;
  msg::Topics t;
  std::string log;
  Recorder ctrl(q, log, 'c'), out(q, log, 'o');
  ctrl.trigger_on(t.vehicle_angular_velocity);
  out.trigger_on(t.actuator_motors);
  ctrl.republish = [&] { t.actuator_motors.publish(msg::actuator_motors_s{}); };
  t.vehicle_angular_velocity.publish(msg::vehicle_angular_velocity_s{});
  q.run_pending();
  EXPECT_EQ(log, "co");
}

TEST(WorkQueue, RunawayLoopIsBounded) {
  core::WorkQueue q;
  msg::Topics t;
  std::string log;
  Recorder a(q, log, 'a');
  a.trigger_on(t.vehicle_command);
  a.republish = [&] { t.vehicle_command.publish(msg::vehicle_command_s{}); };  // triggers itself
  t.vehicle_command.publish(msg::vehicle_command_s{});
  EXPECT_EQ(q.run_pending(10), 10u);
}

TEST(Middleware, NoHeapOnPublishCopyOrSchedule) {
  core::WorkQueue q;
  static msg::Topics t;  // the board's static storage
  std::string log;
  log.reserve(64);
  Recorder r(q, log, 'r');
  r.trigger_on(t.vehicle_angular_velocity);
  core::Subscription<msg::vehicle_angular_velocity_s> sub(t.vehicle_angular_velocity);
  msg::vehicle_angular_velocity_s w{}, out{};
  const long before = g_allocations.load();
  for (int i = 0; i < 20; ++i) {
    w.timestamp = i;
    t.vehicle_angular_velocity.publish(w);
    sub.update(out);
    q.run_pending();
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_EQ(out.timestamp, 19u);
}

TEST(MessageFormats, EveryTopicStartsWithTimestampAndHasUniqueName) {
  msg::Topics t;
  std::set<std::string> names;
  int n = 0;
  t.for_each([&](core::TopicBase& topic) {
    const core::MessageFormat& f = topic.format();
    ++n;
    EXPECT_TRUE(names.insert(f.name).second) << f.name;
    ASSERT_GT(f.field_count, 0);
    EXPECT_STREQ(f.fields[0].name, "timestamp") << f.name;
    EXPECT_EQ(f.fields[0].type, core::FieldType::UInt64) << f.name;
    EXPECT_EQ(f.fields[0].offset, 0) << f.name;
    EXPECT_EQ(t.find(f.name), &topic);
  });
  EXPECT_EQ(n, 23);
  // Each topic stores exactly the struct its table describes (that the table lists every member is
  // NNFC_MSG_FORMAT's static_assert, at compile time).
#define NNFC_X(member, type) EXPECT_EQ(t.member.size(), sizeof(msg::type)) << #member;
  NNFC_TOPICS(NNFC_X)
#undef NNFC_X
  EXPECT_EQ(t.find("no_such_topic"), nullptr);
}

TEST(MessageFormats, FieldTableMatchesTheStruct) {
  const auto& f = core::format_of<msg::vehicle_local_position_s>();
  EXPECT_STREQ(f.name, "vehicle_local_position");
  ASSERT_EQ(f.field_count, 16);
  EXPECT_STREQ(f.fields[2].name, "x");
  EXPECT_EQ(f.fields[2].offset, offsetof(msg::vehicle_local_position_s, x));
  EXPECT_EQ(f.fields[12].type, core::FieldType::Bool);
  const auto& a = core::format_of<msg::actuator_motors_s>();
  EXPECT_EQ(a.fields[2].count, 8);
  EXPECT_EQ(a.fields[2].type, core::FieldType::Float);
  const auto& s = core::format_of<msg::vehicle_status_s>();
  EXPECT_EQ(s.fields[s.field_count - 1].type, core::FieldType::Char);
  EXPECT_EQ(s.fields[s.field_count - 1].count, 48);
}

// A table that forgets a member is caught by the check NNFC_MSG_FORMAT static_asserts (a forgotten last
// member small enough to pass for trailing padding is the one case it cannot see).
struct three_floats_s {
  uint64_t timestamp;
  float a, b, c;
};
using S3 = three_floats_s;
constexpr core::Field kMissingB[] = {NNFC_MSG_FIELD(S3, timestamp), NNFC_MSG_FIELD(S3, a), NNFC_MSG_FIELD(S3, c)};
constexpr core::Field kSwapped[] = {NNFC_MSG_FIELD(S3, timestamp), NNFC_MSG_FIELD(S3, b), NNFC_MSG_FIELD(S3, a),
                                    NNFC_MSG_FIELD(S3, c)};
constexpr core::Field kComplete[] = {NNFC_MSG_FIELD(S3, timestamp), NNFC_MSG_FIELD(S3, a), NNFC_MSG_FIELD(S3, b),
                                     NNFC_MSG_FIELD(S3, c)};
TEST(MessageFormats, IncompleteTableIsDetected) {
  EXPECT_FALSE(core::covers_all_members(core::make_format<S3>("t", kMissingB), alignof(S3)));
  EXPECT_FALSE(core::covers_all_members(core::make_format<S3>("t", kSwapped), alignof(S3)));
  EXPECT_TRUE(core::covers_all_members(core::make_format<S3>("t", kComplete), alignof(S3)));
}

}  // namespace
}  // namespace nnfc
