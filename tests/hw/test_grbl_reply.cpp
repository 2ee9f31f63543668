#include "hw/grbl_reply.h"

#include <gtest/gtest.h>

namespace {

using ink::hw::GrblReply;
using K = GrblReply::Kind;

TEST(GrblReply, ClassifiesGrbl11Lines) {
  EXPECT_EQ(GrblReply::parse("ok\r\n").kind, K::Ok);
  const GrblReply e = GrblReply::parse("error:22\r\n");
  EXPECT_EQ(e.kind, K::Error);
  EXPECT_EQ(e.code, 22);
  const GrblReply a = GrblReply::parse("ALARM:3");
  EXPECT_EQ(a.kind, K::Alarm);
  EXPECT_EQ(a.code, 3);
  const GrblReply s = GrblReply::parse("<Idle|MPos:0.000,0.000,0.000|FS:0,0>\r\n");
  EXPECT_EQ(s.kind, K::Status);
  EXPECT_TRUE(s.idle());
  EXPECT_EQ(GrblReply::parse("<Hold:0|MPos:1,2,3>").state, "Hold:0");
  EXPECT_EQ(GrblReply::parse("[MSG:'$H'|'$X' to unlock]").kind, K::Message);
  EXPECT_EQ(GrblReply::parse("[GC:G0 G54 G17 G21 G90 G94 M5 M9 T0 F0 S0]").kind, K::Message);
  EXPECT_EQ(GrblReply::parse("Grbl 1.1h ['$' for help]\r\n").kind, K::Banner);
  EXPECT_EQ(GrblReply::parse("InkPump 1.0 ['$' for help]").kind, K::Banner);
  EXPECT_EQ(GrblReply::parse("\r\n").kind, K::Empty);
}

TEST(GrblReply, RejectsGarbage) {
  EXPECT_EQ(GrblReply::parse("o\x7fk").kind, K::Garbled);
  EXPECT_EQ(GrblReply::parse("okay").kind, K::Garbled);
  EXPECT_EQ(GrblReply::parse("error:").kind, K::Garbled);
  EXPECT_EQ(GrblReply::parse("error:x1").kind, K::Garbled);
  EXPECT_EQ(GrblReply::parse("ALARM:12345").kind, K::Garbled);
  EXPECT_EQ(GrblReply::parse("<Id le|>").kind, K::Garbled);
}

}  // namespace
