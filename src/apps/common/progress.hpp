#pragma once
// Progress of a long run on stderr: on a terminal a bar with step, simulated time, time step and
// ETA, redrawn in place at most ten times a second; otherwise a plain line at every 10 %.
#include <unistd.h>

#include <chrono>
#include <cstdio>

namespace sph::examples {

class Progress {
 public:
  explicit Progress(double t_end, double t_start = 0)
      : t_end_(t_end),
        t_start_(t_start),
        tty_(isatty(fileno(stderr)) != 0),
        start_(std::chrono::steady_clock::now()),
        last_draw_(start_) {}

  void update(long long step, double t, double dt) {
    const auto now = std::chrono::steady_clock::now();
    const double frac = (t_end_ > t_start_) ? (t - t_start_) / (t_end_ - t_start_) : 1.0;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double eta = frac > 0 ? elapsed * (1 - frac) / frac : 0;
    if (tty_) {
      if (now - last_draw_ < std::chrono::milliseconds(100) && frac < 1) return;
      last_draw_ = now;
      const int width = 30, filled = static_cast<int>(frac * width + 0.5);
      char bar[width + 1];
      for (int k = 0; k < width; ++k) bar[k] = k < filled ? '#' : '.';
      bar[width] = 0;
      std::fprintf(stderr, "\r[%s] %5.1f%%  step %lld  t = %.4g  dt = %.3g  ETA %.0f s   ", bar, 100 * frac, step, t,
                   dt, eta);
      if (frac >= 1) std::fputc('\n', stderr);
    } else {
      const int decile = static_cast<int>(frac * 10 + 1e-9);
      if (decile <= last_decile_) return;
      last_decile_ = decile;
      std::fprintf(stderr, "%3d%%  step %lld  t = %.4g  dt = %.3g  elapsed %.1f s  ETA %.0f s\n", 10 * decile, step, t,
                   dt, elapsed, eta);
    }
    std::fflush(stderr);
  }

 private:
  double t_end_, t_start_;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_draw_;
  int last_decile_ = 0;
};

}  // namespace sph::examples
