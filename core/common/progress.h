#pragma once
// Progress reporting and cancellation for long jobs. Core jobs take a
// Progress&; the CLI passes a terminal bar, the studio a dialog adapter.
#include <chrono>
#include <cstddef>
#include <string>

namespace wildocc {

class Progress {
 public:
  virtual ~Progress() = default;
  virtual void begin(const std::string& label, size_t total) = 0;
  virtual void advance(size_t done) = 0;  // absolute count of finished items
  virtual void end() = 0;
  virtual bool cancelled() const { return false; }
  // Throws Cancelled when the user asked to stop; call between work items.
  void check_cancelled() const;
};

// Reports nothing, never cancels.
class SilentProgress final : public Progress {
 public:
  void begin(const std::string&, size_t) override {}
  void advance(size_t) override {}
  void end() override {}
};

// A bar with rate and ETA on stderr; redraws at most 10 times a second. When
// stderr is not a terminal it prints a line at each 10 % instead. Ctrl+C sets
// the cancel flag (see install_interrupt_handler).
class TerminalProgress final : public Progress {
 public:
  explicit TerminalProgress(bool enabled = true);
  void begin(const std::string& label, size_t total) override;
  void advance(size_t done) override;
  void end() override;
  bool cancelled() const override;

 private:
  void draw(bool final_line);
  bool enabled_;
  bool tty_;
  std::string label_;
  size_t total_ = 0;
  size_t done_ = 0;
  int last_decile_ = -1;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

// SIGINT sets a flag that TerminalProgress::cancelled() reports; a second
// SIGINT kills the process the ordinary way.
void install_interrupt_handler();
bool interrupt_requested();

}  // namespace wildocc
