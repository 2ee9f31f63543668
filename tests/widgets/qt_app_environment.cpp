// One QApplication for the whole GUI test binary, on the offscreen platform unless one is set
// (QT_QPA_PLATFORM=xcb under xvfb-run works too). Settings and recovery files go to Qt's test
// locations, never to the user's.
#include <gtest/gtest.h>

#include <QApplication>
#include <QStandardPaths>

namespace {

class QtAppEnvironment : public ::testing::Environment {
 public:
  void SetUp() override {
    if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
    QStandardPaths::setTestModeEnabled(true);
    static int argc = 1;
    static char name[] = "ink_widgets_test";
    static char* argv[] = {name, nullptr};
    app_ = new QApplication(argc, argv);
    QApplication::setOrganizationName("InkStudioTest");
    QApplication::setApplicationName("inkstudio-test");
  }
  void TearDown() override {
    delete app_;
    app_ = nullptr;
  }

 private:
  QApplication* app_ = nullptr;
};

const auto* const kEnv = ::testing::AddGlobalTestEnvironment(new QtAppEnvironment);

}  // namespace
