// A fixture for tests that drive the `coalesce` command line in-process:
// a fresh temporary folder per test, files written into it, and the entry
// point called with its output captured.
#ifndef COALESCE_TESTS_CLI_CLI_TEST_H_
#define COALESCE_TESTS_CLI_CLI_TEST_H_

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/cli/bad_files.h"
#include "tools/cli/app.h"

namespace coalesce::cli {

class CliTest : public ::testing::Test {
 protected:
  // The folder is named after the process and the test, so parallel test
  // processes and the tests of one suite never share it; it is removed after.
  void SetUp() override {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("coalesce-" + std::string(info->test_suite_name()) + "-" + std::to_string(getpid()) +
            "-" + info->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // Writes `text` to dir_/name (creating its folders); returns the path.
  std::filesystem::path Write(const std::filesystem::path& name, const std::string& text) {
    const std::filesystem::path p = dir_ / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p;
  }
  // `coalesce ARGS...`; the output lands in out_ and err_ (cleared first).
  int Main(const std::vector<std::string>& args) {
    out_.str("");
    err_.str("");
    Io io{out_, err_, false};
    return cli::Main(args, io);
  }
  // `coalesce run ARGS...`.
  int Run(std::vector<std::string> args) {
    args.insert(args.begin(), "run");
    return Main(args);
  }

  std::filesystem::path dir_;
  std::ostringstream out_, err_;
};

}  // namespace coalesce::cli

#endif  // COALESCE_TESTS_CLI_CLI_TEST_H_
