#include "hw/session_log.h"
#include "core/util/version.h"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <fstream>

namespace {

TEST(SessionLog, EscapeRoundTrip) {
  const std::string raw = std::string("ok\r\n\x18?\\ \x7f", 9);
  const std::string e = ink::hw::SessionLog::escape(raw);
  EXPECT_EQ(e, "ok\\r\\n\\x18?\\\\ \\x7f");
  EXPECT_EQ(ink::hw::SessionLog::unescape(e), raw);
}

TEST(SessionLog, RecordsSurviveACrash) {
  const std::string path =
      ::testing::TempDir() + "/" + std::to_string(::getpid()) + "_crash_session.log";
  std::remove(path.c_str());
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ink::hw::SessionLog log(path);
    for (int i = 0; i < 100; ++i) log.sent("arm", "G1 X" + std::to_string(i) + "\n");
    log.received("arm", "ok\r\n");
    ::abort();  // no destructor, no flush: what was logged must already be in the file
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status));
  std::ifstream in(path);
  std::string line;
  // First the build that wrote the log.
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line.substr(28), std::string("host # inkstudio ") + ink::version_string());
  int n = 0;
  while (std::getline(in, line)) {
    // "2026-12-14T01:02:03.123456Z arm > G1 X0\n"
    ASSERT_EQ(line.size() > 28 && line[10] == 'T' && line[26] == 'Z', true) << line;
    if (n < 100)
      EXPECT_EQ(line.substr(28), "arm > G1 X" + std::to_string(n) + "\\n");
    else
      EXPECT_EQ(line.substr(28), "arm < ok\\r\\n");
    ++n;
  }
  EXPECT_EQ(n, 101);
  std::remove(path.c_str());
}

}  // namespace
