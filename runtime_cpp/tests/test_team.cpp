// Cooperative states and the team-message protocol: the verified two-agent
// traces of engine.md §9.5 (100 ms ticks, priorities A = 1, B = 2).
#include "test_support.h"

namespace xabsl::test {
namespace {

const char* kCapacityThenSync =
    "0 0 1 root 0 "
    "3 wait n cap c 1 sync s 2 wait "
    "0 0 i g s v 100 t cap t wait "
    "0 0 i x t wait i g s v 300 t sync t cap "
    "0 0 t sync "
    "1 ag root";

const char* kSyncOnly =
    "0 0 1 root 0 "
    "2 wait n sync s 2 wait "
    "0 0 i g s v 100 t sync t wait "
    "0 0 t sync "
    "1 ag root";

struct Team {
  Rig a, b;
  TeamMessage fromA, fromB;
  Team(const char* ic, int syncTicks) {
    a.load(ic);
    b.load(ic);
    a.engine.setAgentPriority(1);
    b.engine.setAgentPriority(2);
    a.engine.setSynchronizationTicks(syncTicks);
    b.engine.setSynchronizationTicks(syncTicks);
  }
  void tick(TimeMs t) {
    a.engine.prepareIncomingMessages();
    b.engine.prepareIncomingMessages();
    a.engine.processIncomingMessage(fromB);
    b.engine.processIncomingMessage(fromA);
    a.engine.execute(t);
    b.engine.execute(t);
    a.engine.generateOutgoingMessage(fromA);
    b.engine.generateOutgoingMessage(fromB);
  }
  std::string states() { return a.tree() + " / " + b.tree(); }
};

TEST(Team, CapacityArbitrationByPriority) {
  Team t(kCapacityThenSync, 2);
  EXPECT_EQ(t.a.engine.cooperativeStateCount(), 2);
  t.tick(0);
  t.tick(100);
  EXPECT_EQ(t.states(), "root:wait / root:wait");
  EXPECT_EQ(t.fromA.coopStatesEntering, std::vector<int>{0});
  t.tick(200);
  EXPECT_EQ(t.states(), "root:wait / root:wait");
  t.tick(300);
  EXPECT_EQ(t.states(), "root:wait / root:cap");
  EXPECT_EQ(t.fromB.coopStatesExecuted, std::vector<int>{0});
  for (TimeMs time = 400; time <= 1500; time += 100) {
    t.tick(time);
    EXPECT_EQ(t.states(), "root:wait / root:cap") << time;  // B cannot enter sync alone
  }
}

TEST(Team, CapacityWithoutSynchronizationTicksOscillates) {
  Team t(kCapacityThenSync, 0);
  t.tick(0);
  for (TimeMs time = 100; time <= 900; time += 200) {
    t.tick(time);
    EXPECT_EQ(t.states(), "root:cap / root:cap") << time;
    t.tick(time + 100);
    EXPECT_EQ(t.states(), "root:wait / root:wait") << time + 100;
    EXPECT_TRUE(t.a.node("root")->transitioned);
  }
}

TEST(Team, SynchronizedStateEnteredTogether) {
  for (int ticks : {2, 0}) {
    Team t(kSyncOnly, ticks);
    TimeMs enter = ticks == 2 ? 300 : 200;
    for (TimeMs time = 0; time < enter; time += 100) {
      t.tick(time);
      EXPECT_EQ(t.states(), "root:wait / root:wait") << ticks << " " << time;
    }
    t.tick(enter);
    EXPECT_EQ(t.states(), "root:sync / root:sync") << ticks;
  }
}

TEST(Team, RefusedTransitionKeepsStateTimer) {
  Team t(kSyncOnly, 2);
  t.tick(0);
  t.tick(100);
  t.tick(200);
  EXPECT_EQ(t.a.node("root")->stateTime, 200u);
  EXPECT_EQ(t.a.node("root")->decisionTarget, 1);  // asked for sync, refused
  EXPECT_FALSE(t.a.node("root")->transitioned);
}

TEST(Team, WithoutPrepareSynchronizedStatesAreNeverEntered) {
  Rig r;
  r.load(kSyncOnly);
  r.engine.setSynchronizationTicks(0);
  for (TimeMs time = 0; time < 1000; time += 100) r.engine.execute(time);
  EXPECT_EQ(r.tree(), "root:wait");
}

TEST(Team, HostileMessageIdsAreIgnored) {
  Rig r;
  r.load(kSyncOnly);
  TeamMessage m;
  m.coopStatesExecuted = {-1, 5, 1000000};
  m.coopStatesEntering = {-7};
  r.engine.prepareIncomingMessages();
  r.engine.processIncomingMessage(m);
  r.engine.execute(0);
  EXPECT_EQ(r.tree(), "root:wait");
}

}  // namespace
}  // namespace xabsl::test
