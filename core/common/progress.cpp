#include "core/common/progress.h"

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>

#include "core/common/error.h"

namespace wildocc {

namespace {
std::atomic<bool> g_interrupted{false};

extern "C" void on_interrupt(int) {
  if (g_interrupted.exchange(true)) {
    std::signal(SIGINT, SIG_DFL);
    std::raise(SIGINT);
  }
}

std::string format_seconds(double s) {
  if (s < 0 || s > 1e7) return "--:--";
  int total = static_cast<int>(s + 0.5);
  char buf[32];
  if (total >= 3600)
    std::snprintf(buf, sizeof buf, "%d:%02d:%02d", total / 3600, total / 60 % 60, total % 60);
  else
    std::snprintf(buf, sizeof buf, "%02d:%02d", total / 60, total % 60);
  return buf;
}
}  // namespace

void Progress::check_cancelled() const {
  if (cancelled()) throw Cancelled();
}

void install_interrupt_handler() { std::signal(SIGINT, on_interrupt); }
bool interrupt_requested() { return g_interrupted.load(); }

TerminalProgress::TerminalProgress(bool enabled) : enabled_(enabled), tty_(::isatty(STDERR_FILENO) != 0) {}

void TerminalProgress::begin(const std::string& label, size_t total) {
  label_ = label;
  total_ = total;
  done_ = 0;
  last_decile_ = -1;
  start_ = last_draw_ = std::chrono::steady_clock::now();
  draw(false);
}

void TerminalProgress::advance(size_t done) {
  done_ = done;
  auto now = std::chrono::steady_clock::now();
  if (tty_ && now - last_draw_ < std::chrono::milliseconds(100) && done_ < total_) return;
  last_draw_ = now;
  draw(false);
}

void TerminalProgress::end() { draw(true); }

bool TerminalProgress::cancelled() const { return interrupt_requested(); }

void TerminalProgress::draw(bool final_line) {
  if (!enabled_) return;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double fraction = total_ ? static_cast<double>(done_) / static_cast<double>(total_) : 1.0;
  const double rate = elapsed > 0 ? static_cast<double>(done_) / elapsed : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total_ - done_) / rate : -1.0;
  if (!tty_) {
    int decile = static_cast<int>(fraction * 10);
    if (decile == last_decile_ && (!final_line || decile == 10)) return;
    last_decile_ = decile;
    std::fprintf(stderr, "%s: %zu/%zu (%.0f%%) %.1f/s elapsed %s\n", label_.c_str(), done_, total_,
                 fraction * 100, rate, format_seconds(elapsed).c_str());
    return;
  }
  constexpr int width = 30;
  int filled = static_cast<int>(fraction * width);
  std::string bar(static_cast<size_t>(filled), '#');
  bar.resize(width, '.');
  std::fprintf(stderr, "\r%s [%s] %zu/%zu %5.1f%% %.1f/s %s %s", label_.c_str(), bar.c_str(), done_, total_,
               fraction * 100, rate, final_line ? "took" : "ETA",
               format_seconds(final_line ? elapsed : eta).c_str());
  if (final_line) std::fputc('\n', stderr);
  std::fflush(stderr);
}

}  // namespace wildocc
