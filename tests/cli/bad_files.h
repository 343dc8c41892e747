// Bad-input suites: every `.yaml` file in a folder must fail to load with
// exactly the message in its sidecar `.expected` file.
#ifndef COALESCE_TESTS_CLI_BAD_FILES_H_
#define COALESCE_TESTS_CLI_BAD_FILES_H_

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "sim/yaml_file.h"

namespace coalesce::cli {

using sim::LoadError;

inline std::string ReadText(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::string TrimEnd(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  return s;
}

// Calls `load(text, path)` for every .yaml file in `dir` (sorted) and expects
// a LoadError whose message, with `dir`'s parent folder stripped from the
// front, equals the .expected file. A file without an expectation fails.
inline void ExpectEveryBadFileFails(
    const std::filesystem::path& dir, size_t min_files,
    const std::function<void(const std::string& text, const std::string& path)>& load) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() == ".yaml") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  EXPECT_GE(files.size(), min_files);
  const std::string strip = dir.parent_path().string() + "/";
  for (const std::filesystem::path& file : files) {
    SCOPED_TRACE(file.filename().string());
    std::filesystem::path expected_file = file;
    expected_file.replace_extension(".expected");
    ASSERT_TRUE(std::filesystem::exists(expected_file)) << "no expectation for " << file;
    try {
      load(ReadText(file), file.string());
      ADD_FAILURE() << file << " loaded without error";
    } catch (const LoadError& e) {
      std::string what = e.what();
      if (what.rfind(strip, 0) == 0) what = what.substr(strip.size());
      EXPECT_EQ(what, TrimEnd(ReadText(expected_file)));
    }
  }
}

}  // namespace coalesce::cli

#endif  // COALESCE_TESTS_CLI_BAD_FILES_H_
