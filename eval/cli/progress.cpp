#include "eval/cli/progress.h"

#include <time.h>
#include <unistd.h>

#include <cstdio>

namespace semnav::cli {

double ProcessCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

Progress::Progress(std::string what, std::int64_t total, bool quiet, double plain_interval_s)
    : what_(std::move(what)),
      total_(total > 0 ? total : 1),
      quiet_(quiet),
      tty_(::isatty(STDERR_FILENO) == 1),
      plain_interval_s_(plain_interval_s),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

Progress::~Progress() {
  if (!finished_ && tty_ && !quiet_) std::fputc('\n', stderr);
}

void Progress::Update(std::int64_t done) {
  if (start_done_ < 0) start_done_ = done;  // a resumed run rates only the new work
  done_ = done;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_draw_).count();
  if (since >= (tty_ ? 0.2 : plain_interval_s_)) Draw(false);
}

void Progress::Finish() {
  done_ = std::max(done_, std::int64_t{0});
  Draw(true);
  finished_ = true;
}

void Progress::Draw(bool final) {
  last_draw_ = std::chrono::steady_clock::now();
  if (quiet_) return;
  const double elapsed = std::chrono::duration<double>(last_draw_ - start_).count();
  const double new_items = static_cast<double>(done_ - std::max<std::int64_t>(start_done_, 0));
  const double rate = elapsed > 0 ? new_items / elapsed : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total_ - done_) / rate : 0.0;
  const double fraction = static_cast<double>(done_) / static_cast<double>(total_);
  char line[200];
  if (final) {
    std::snprintf(line, sizeof line, "%lld/%lld %s in %.1f s (%.2f %s/s)",
                  static_cast<long long>(done_), static_cast<long long>(total_), what_.c_str(),
                  elapsed, rate, what_.c_str());
  } else if (tty_) {
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(fraction * kWidth);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(kWidth, '.');
    std::snprintf(line, sizeof line, "[%s] %5.1f%% %lld/%lld %s %.1f/s ETA %.0f s", bar.c_str(),
                  100.0 * fraction, static_cast<long long>(done_),
                  static_cast<long long>(total_), what_.c_str(), rate, eta);
  } else {
    std::snprintf(line, sizeof line, "%5.1f%% %lld/%lld %s, %.1f/s, ETA %.0f s", 100.0 * fraction,
                  static_cast<long long>(done_), static_cast<long long>(total_), what_.c_str(),
                  rate, eta);
  }
  if (tty_) {
    std::fprintf(stderr, "\r\033[K%s%s", line, final ? "\n" : "");
  } else {
    std::fprintf(stderr, "%s\n", line);
  }
  std::fflush(stderr);
}

}  // namespace semnav::cli
