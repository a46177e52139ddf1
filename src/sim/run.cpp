#include "sim/run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <ostream>

namespace sphlub {

void ObserverList::on_start(const Run& run) {
  for (auto* o : list_) o->on_start(run);
}
void ObserverList::on_step(const Run& run, long k) {
  for (auto* o : list_) o->on_step(run, k);
}
void ObserverList::on_sample(const Run& run) {
  for (auto* o : list_) o->on_sample(run);
}
void ObserverList::on_end(const Run& run) {
  for (auto* o : list_) o->on_end(run);
}

bool Run::drive(std::ostream* progress, RunObserver* observer) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  auto last_print = t0;
  const long steps = planned_steps();
  const long k_start = loop_k_;  // > 0 when continuing from a checkpoint
  driven_ = 0;
  if (!loop_started_) {
    loop_started_ = true;
    start();
    if (observer) observer->on_start(*this);
  }
  bool interrupted = false;
  for (long k = loop_k_ + 1; k <= steps; ++k) {
    const bool sampled = advance(k);
    if (sampled && observer) observer->on_sample(*this);
    const auto now = clock::now();
    // on a terminal one line updated in place twice a second, otherwise a plain line at the
    // interval (files, CI)
    const double interval = progress_tty_ ? 0.5 : scene_.output.progress_interval;
    if (progress &&
        (std::chrono::duration<double>(now - last_print).count() > interval || k == steps)) {
      last_print = now;
      const double el = std::max(std::chrono::duration<double>(now - t0).count(), 1e-9);
      const double rate = static_cast<double>(k - k_start) / el;
      const double eta = static_cast<double>(steps - k) / rate;
      const std::string eta_text = eta < 120.0    ? fmt::format("{:.0f} s", eta)
                                   : eta < 7200.0 ? fmt::format("{:.0f} min", eta / 60.0)
                                                  : fmt::format("{:.1f} h", eta / 3600.0);
      const std::string line = fmt::format(
          "  step {:>8}/{} ({:.0f} %)  {}  {:.3g} steps/s ({:.3g} {}-steps/s)  ETA {}", k, steps,
          100.0 * static_cast<double>(k) / static_cast<double>(steps), progress_status(), rate,
          rate * progress_particles(), progress_unit(), eta_text);
      if (progress_tty_)
        *progress << "\r" << line << "\x1b[K" << (k == steps ? "\n" : "");
      else
        *progress << line << "\n";
      progress->flush();
    }
    loop_k_ = k;
    driven_ = k - k_start;
    if (observer) observer->on_step(*this, k);  // the run state is complete for step k here
    if (k < steps && ((stop_flag_ && *stop_flag_) || (stop_at_ > 0 && k >= stop_at_))) {
      interrupted = true;
      if (progress && progress_tty_) *progress << "\n";
      break;
    }
  }
  if (observer) observer->on_end(*this);
  return interrupted;
}

}  // namespace sphlub
