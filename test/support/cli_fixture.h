// The fixture of the end-to-end tests of the ris command-line program: a scratch folder with a store path,
// and ris(args) that runs the program and returns its exit code and output.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <initializer_list>
#include <string>

namespace ris::test {

struct Result {
  int code;
  std::string out;  // stdout and stderr together
};

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("ris_cli_" + std::to_string(::getpid()) + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    db_ = (dir_ / "k.db").string();
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  Result ris(const std::string& args) const {
    const std::string cmd = std::string(RIS_BINARY) + " " + args + " 2>&1";
    FILE* pipe = ::popen(cmd.c_str(), "r");
    std::string out;
    std::array<char, 4096> buf{};
    while (pipe && std::fgets(buf.data(), buf.size(), pipe)) out += buf.data();
    const int status = pipe ? ::pclose(pipe) : -1;
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
  }
  std::string db() const { return " --db " + db_; }
  /// Runs `args`: success when ris exits with `code` and its output holds every one of `parts`.
  ::testing::AssertionResult fails(const std::string& args, int code, std::initializer_list<std::string> parts) const {
    const Result r = ris(args);
    if (r.code != code) return ::testing::AssertionFailure() << "ris " << args << ": exit " << r.code << ", expected " << code << "\n" << r.out;
    for (const std::string& part : parts)
      if (r.out.find(part) == std::string::npos)
        return ::testing::AssertionFailure() << "ris " << args << ": the output lacks '" << part << "'\n" << r.out;
    return ::testing::AssertionSuccess();
  }

  std::filesystem::path dir_;
  std::string db_;
};

}  // namespace ris::test
