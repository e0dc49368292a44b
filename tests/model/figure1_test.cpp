/// One test per transition of the reconstructed Figure 1 (protocol.md §2), driven through
/// the async semantics' fine-grained actions.

#include <gtest/gtest.h>

#include "tests/model/model_fixture.hpp"

namespace sortcheck::testing {
namespace {

class Figure1 : public ::testing::Test {
 protected:
  const ObjectSortingModel m = make_model(three_columns, Semantics::Async);
  WorldState s = initial(m);

  /// r1 steps onto (0,1) and finds o1 (n=2), broadcasting help.
  void r1_finds_o1() {
    s = take(m, s, step(0));  // (0,0): nothing, move on.
    s = take(m, s, step(0));  // (0,1): o1.
  }
};

TEST_F(Figure1, SearchingFindsSmallObjectGoesMoving) {
  s = take(m, s, step(1));
  s = take(m, s, step(1));
  EXPECT_EQ(s.agents[1].phase, Phase::Moving);
  EXPECT_EQ(s.objects[1].status, ObjectStatus::Carried);
  EXPECT_TRUE(s.in_flight.empty());
}

TEST_F(Figure1, SearchingFindsLargeObjectBroadcastsHelpGoesWaiting) {
  r1_finds_o1();
  EXPECT_EQ(s.agents[0].phase, Phase::Waiting);
  EXPECT_EQ(s.objects[0].status, ObjectStatus::Waiting);
  EXPECT_EQ(messages(s, MessageKind::Help, 0, 1), 1);
  EXPECT_EQ(messages(s, MessageKind::Help, 0, 2), 1);
  EXPECT_EQ(messages(s, MessageKind::Help, 0, 0), 0);
}

TEST_F(Figure1, SweepExhaustedBroadcastsSubFinGoesSubFinish) {
  s = take(m, s, step(2));
  s = take(m, s, step(2));
  EXPECT_EQ(s.agents[2].phase, Phase::SubFinish);
  EXPECT_EQ(messages(s, MessageKind::SubFin, 2, 0), 1);
  EXPECT_EQ(messages(s, MessageKind::SubFin, 2, 1), 1);
}

TEST_F(Figure1, UnfinishedAgentAnswersSubFinWithBusy) {
  s = take(m, s, step(2));
  s = take(m, s, step(2));
  s = take(m, s, deliver(2, 0));
  EXPECT_EQ(messages(s, MessageKind::Busy, 0, 2), 1);
  s = take(m, s, deliver(0, 2));
  EXPECT_EQ(s.agents[2].phase, Phase::Idle);  // SUB-FINISH --busy--> IDLE
}

TEST_F(Figure1, SearchingAcceptsHelpGoesSReplyWithWillHelp) {
  r1_finds_o1();
  s = take(m, s, deliver(0, 1));
  EXPECT_EQ(s.agents[1].phase, Phase::Searching);  // Queued until its own step.
  s = take(m, s, step(1));
  EXPECT_EQ(s.agents[1].phase, Phase::SReply);
  EXPECT_EQ(messages(s, MessageKind::WillHelp, 1, 0), 1);
}

TEST_F(Figure1, IdleAcceptsHelpGoesIReply) {
  s = take(m, s, step(2));
  s = take(m, s, step(2));  // r3 SUB-FINISH
  s = take(m, s, deliver(2, 0));
  s = take(m, s, deliver(0, 2));  // busy: r3 IDLE
  r1_finds_o1();
  s = take(m, s, deliver(0, 2));
  s = take(m, s, step(2));
  EXPECT_EQ(s.agents[2].phase, Phase::IReply);
}

TEST_F(Figure1, WaitingFinderAcceptsNeededPartnerAndRejectsTheRest) {
  r1_finds_o1();
  s = take(m, s, deliver(0, 1));
  s = take(m, s, deliver(0, 2));
  s = take(m, s, step(1));  // r2 offers
  s = take(m, s, step(2));  // r3 offers
  s = take(m, s, deliver(1, 0));
  EXPECT_EQ(s.agents[0].partners, 1);
  EXPECT_EQ(messages(s, MessageKind::Accept, 0, 1), 1);
  s = take(m, s, deliver(2, 0));
  EXPECT_EQ(messages(s, MessageKind::Reject, 0, 2), 1);  // n1 - 1 = 1 partner is enough.
  s = take(m, s, deliver(0, 1));
  EXPECT_EQ(s.agents[1].phase, Phase::Helping);  // S-REPLY --accept--> HELPING
  s = take(m, s, deliver(0, 2));
  EXPECT_EQ(s.agents[2].phase, Phase::Searching);  // S-REPLY --reject--> SEARCHING
}

TEST_F(Figure1, HelperArrivingCompletesGroupAndAllMove) {
  r1_finds_o1();
  s = take(m, s, deliver(0, 1));
  s = take(m, s, step(1));
  s = take(m, s, deliver(1, 0));
  s = take(m, s, deliver(0, 1));
  s = take(m, s, step(1));  // (1,0) -> (0,0)
  EXPECT_EQ(s.agents[1].phase, Phase::Helping);
  s = take(m, s, step(1));  // (0,0) -> (0,1): arrives, group 2 of 2.
  EXPECT_EQ(s.agents[1].phase, Phase::Moving);
  EXPECT_EQ(s.agents[0].phase, Phase::Moving);
  EXPECT_EQ(s.objects[0].status, ObjectStatus::Carried);
}

TEST_F(Figure1, MovingDeliversThenReturnsThenSearches) {
  s = take(m, s, step(1));
  s = take(m, s, step(1));  // r2 MOVING with o2 from (1,1) to (1,0)
  s = take(m, s, carry(1));
  EXPECT_EQ(s.objects[1].status, ObjectStatus::Delivered);
  EXPECT_EQ(s.agents[1].phase, Phase::Returning);  // MOVING --delivered--> RETURNING
  s = take(m, s, step(1));                         // back to (1,1), its sweep point
  EXPECT_EQ(s.agents[1].phase, Phase::Searching);
  EXPECT_EQ(s.agents[1].pos, (Cell{1, 1}));
}

TEST_F(Figure1, WaitingDoesNotAcceptHelpItIsQueued) {
  r1_finds_o1();
  // r2 finds nothing helpful yet; give r1 a help from a second large finder by hand.
  s.held.push_back({0, 1});
  EXPECT_FALSE(step_enabled(m, s, 0));  // WAITING: when-help refuses, nothing to do.
}

TEST_F(Figure1, SubFinKnownFromAllAgentsGoesFinish) {
  WorldState t = s;
  for (auto& a : t.agents) a.phase = Phase::Idle;
  t.objects[0].status = t.objects[1].status = ObjectStatus::Delivered;
  for (auto& w : t.sub_fin) w = 0b111;
  t = take(m, t, step(0));
  EXPECT_EQ(t.agents[0].phase, Phase::Finish);
  t = take(m, t, step(1));
  t = take(m, t, step(2));
  EXPECT_TRUE(m.is_valid_end(t));
}

TEST_F(Figure1, IReturningBecomesIdleInPlace) {
  WorldState t = s;
  t.agents[2].phase = Phase::IReturning;
  t.agents[2].pos = {0, 1};
  t = take(m, t, step(2));
  EXPECT_EQ(t.agents[2].phase, Phase::Idle);
  EXPECT_EQ(t.agents[2].pos, (Cell{0, 1}));
}

TEST_F(Figure1, StaleWillHelpIsRejectedInAnyState) {
  // r2 offers for o1 while r1 is not waiting for it (it never found it): rejected.
  WorldState t = s;
  t.agents[1].phase = Phase::SReply;
  t.agents[1].object = 0;
  t.in_flight.push_back(
      {.to = 0, .from = 1, .kind = MessageKind::WillHelp, .object = 0, .pos = {1, 0}});
  t = take(m, t, deliver(1, 0));
  EXPECT_EQ(messages(t, MessageKind::Reject, 0, 1), 1);
}

TEST(Sync, MessagesSentInUnitTArriveInUnitTPlusOne) {
  const auto m = make_model(three_columns, Semantics::Sync);
  std::vector<Action> acts;
  WorldState s = initial(m);
  s = m.next_state(s, {.kind = ActionKind::Tick});
  s = m.next_state(s, {.kind = ActionKind::Tick});  // t=1: r1 finds o1, r3 finishes its sweep.
  EXPECT_EQ(s.agents[0].phase, Phase::Waiting);
  EXPECT_EQ(messages(s, MessageKind::Help, 0, 1), 1);
  s = m.next_state(s, {.kind = ActionKind::Tick});  // t=2: help delivered, r2 carries o2.
  EXPECT_EQ(messages(s, MessageKind::Help, 0, 1), 0);
}

TEST(Sync, LatencyTwoLetsEachMessageArriveEarlyOrLate) {
  const auto m = make_model(three_columns, Semantics::Sync, "base", 2);
  WorldState s = initial(m);
  s = m.next_state(s, {.kind = ActionKind::Tick});
  s = m.next_state(s, {.kind = ActionKind::Tick});
  // In flight: help o1 to r2, r3 and sub-fin from r3 to r1, r2. Each may arrive now or
  // next unit: 2^4 resolutions of the next tick.
  ASSERT_EQ(s.in_flight.size(), 4u);
  std::vector<Action> acts;
  m.actions(s, acts);
  EXPECT_EQ(acts.size(), 16u);
}

}  // namespace
}  // namespace sortcheck::testing
