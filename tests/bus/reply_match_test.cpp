// bus::ReplyMatch against scripted request and reply sequences whose answers are worked out here
// from the rule (the n-th reply answers the n-th request), not read back from the class.
#include <gtest/gtest.h>

#include "minorctl/bus/reply_match.hpp"

namespace {

using minorctl::bus::ReplyMatch;
using Reply = ReplyMatch::Reply;

TEST(ReplyMatch, OneReplyPerRequestInOrderIsEachCyclesFeedback) {
  ReplyMatch m;
  for (int k = 0; k < 100; ++k) {
    m.on_request();
    m.begin_cycle();
    EXPECT_FALSE(m.fresh());
    EXPECT_EQ(m.on_reply(), Reply::kUse);
    EXPECT_TRUE(m.fresh());
    EXPECT_TRUE(m.end_collection(true));
  }
  EXPECT_EQ(m.stale_replies(), 0u);
  EXPECT_EQ(m.late_replies(), 0u);
  EXPECT_EQ(m.surplus_in_window(), 0);
}

// Two bring-up requests (a command and its retry), then the one whose answer counts.
TEST(ReplyMatch, RepliesToRequestsBeforeTheAwaitedOneAreStale) {
  ReplyMatch m;
  m.on_request();
  m.on_request();
  EXPECT_EQ(m.on_reply(), Reply::kUse);  // nothing awaited yet: any reply says the drive is there
  m.on_request();
  m.await_last();
  EXPECT_EQ(m.on_reply(), Reply::kStale);  // answers the retry
  EXPECT_FALSE(m.answered_awaited());
  EXPECT_EQ(m.on_reply(), Reply::kUse);
  EXPECT_TRUE(m.answered_awaited());
  EXPECT_EQ(m.stale_replies(), 1u);
}

TEST(ReplyMatch, ForgottenRequestsAreNotAwaited) {
  ReplyMatch m;
  for (int k = 0; k < 5; ++k) m.on_request();  // a drive silent in rest mode
  m.forget_unanswered();
  m.on_request();
  m.await_last();
  EXPECT_EQ(m.on_reply(), Reply::kUse);
  EXPECT_TRUE(m.answered_awaited());
}

// Cycle 1's reply comes in cycle 2, before cycle 2's: written off, then taken back.
TEST(ReplyMatch, ALateReplyIsNotTheNextCyclesAndTheNewestStands) {
  ReplyMatch m;
  m.on_request();
  m.begin_cycle();
  EXPECT_FALSE(m.end_collection(true));  // missed: written off
  m.on_request();
  m.begin_cycle();
  EXPECT_EQ(m.on_reply(), Reply::kUse);  // the late one (or the awaited one after a loss)
  EXPECT_FALSE(m.fresh());               // which, only a second reply or the deadline says
  EXPECT_EQ(m.on_reply(), Reply::kUse);  // the awaited one
  EXPECT_TRUE(m.fresh());
  EXPECT_TRUE(m.end_collection(true));
  EXPECT_EQ(m.late_replies(), 1u);
  EXPECT_EQ(m.surplus_in_window(), 0);
  // In step again: the next cycle's reply is fresh at once.
  m.on_request();
  m.begin_cycle();
  EXPECT_EQ(m.on_reply(), Reply::kUse);
  EXPECT_TRUE(m.fresh());
}

// A lost reply: after the write-off, one reply and no second by the deadline is the awaited one.
TEST(ReplyMatch, ALostReplyCostsOneCycle) {
  ReplyMatch m;
  m.on_request();
  m.begin_cycle();
  EXPECT_FALSE(m.end_collection(true));
  for (int k = 0; k < 10; ++k) {
    m.on_request();
    m.begin_cycle();
    EXPECT_EQ(m.on_reply(), Reply::kUse);
    EXPECT_EQ(m.fresh(), k > 0) << k;  // only the cycle after the loss waits for its deadline
    EXPECT_TRUE(m.end_collection(true));
  }
  EXPECT_EQ(m.late_replies(), 0u);
}

// Not allowed to write off (a drive not yet enabled): the count holds, later replies are stale.
TEST(ReplyMatch, WithoutAWriteOffAMissedReplyStaysAwaited) {
  ReplyMatch m;
  m.on_request();
  m.begin_cycle();
  EXPECT_FALSE(m.end_collection(false));
  m.on_request();
  m.begin_cycle();
  EXPECT_EQ(m.on_reply(), Reply::kStale);  // answers the first request
  EXPECT_EQ(m.on_reply(), Reply::kUse);
  EXPECT_TRUE(m.end_collection(false));
}

TEST(ReplyMatch, SurplusRepliesAreSummedOverTheWindow) {
  ReplyMatch m;
  for (int k = 0; k < 20; ++k) {
    m.on_request();
    m.begin_cycle();
    (void)m.on_reply();
    if (k % 4 == 0) (void)m.on_reply();  // one more than asked, every 4th cycle
    // Surplus in this cycle and the 7 before it: the 4th cycles among k-7..k.
    int want = 0;
    for (int c = k - 7; c <= k; ++c) want += c >= 0 && c % 4 == 0 ? 1 : 0;
    EXPECT_EQ(m.surplus_in_window(), want) << k;
    (void)m.end_collection(true);
  }
}

}  // namespace
