#pragma once
// Error types of the core library. Every bad input is reported as a DataError
// naming the file and what is wrong with it; callers (CLI, studio) show the
// message and never crash.
#include <filesystem>
#include <stdexcept>
#include <string>

namespace wildocc {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Bad or missing input data. what() is "<file>: <problem>".
class DataError : public Error {
 public:
  DataError(const std::filesystem::path& file, const std::string& problem)
      : Error(file.string() + ": " + problem), file_(file), problem_(problem) {}
  const std::filesystem::path& file() const { return file_; }
  const std::string& problem() const { return problem_; }

 private:
  std::filesystem::path file_;
  std::string problem_;
};

// A long job stopped because the user asked it to.
class Cancelled : public Error {
 public:
  Cancelled() : Error("cancelled") {}
};

}  // namespace wildocc
