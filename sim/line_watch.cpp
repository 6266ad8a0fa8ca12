#include "sim/line_watch.hpp"

#include <algorithm>

namespace sbs::sim {
namespace {
constexpr double eps_s = 1e-9;  ///< boundaries are sums of cycles: compare with slack
}

line_watch::line_watch(const line_spec& spec) : spec_(spec) {}

void line_watch::close(open_line& l) {
  if (l.event < 0) return;
  auto& e = events_[static_cast<std::size_t>(l.event)];
  e.end_s = l.last_s;
  e.robots.assign(l.robots.begin(), l.robots.end());
  e.side_push = l.side_push;
  recent_.push_back(static_cast<std::size_t>(l.event));
}

void line_watch::update(double now, const std::vector<line_chain>& found, const std::vector<std::size_t>& side_pushers) {
  // Lines gone longer than break_s end.
  for (auto it = open_.begin(); it != open_.end();) {
    if (now - it->second.last_s > spec_.break_s + eps_s) {
      close(it->second);
      it = open_.erase(it);
    } else {
      ++it;
    }
  }
  // Every box with a line now: its open line goes on, or one starts.
  for (const auto& c : found) {
    auto [it, fresh] = open_.try_emplace(c.box);
    auto& l = it->second;
    if (fresh) l.start_s = now;
    l.last_s = now;
    l.robots.insert(c.robots.begin(), c.robots.end());
  }
  for (auto& [box, l] : open_) {
    if (l.event < 0 && l.last_s - l.start_s >= spec_.min_hold_s - eps_s) {
      l.event = static_cast<long>(events_.size());
      events_.push_back({box, l.start_s, l.last_s, false, {}});
    }
    if (l.event >= 0) {
      auto& e = events_[static_cast<std::size_t>(l.event)];
      e.end_s = l.last_s;
      if (e.robots.size() != l.robots.size()) e.robots.assign(l.robots.begin(), l.robots.end());
    }
  }
  // Side-pushes: of open lines' robots, and of robots of lines closed within the window.
  std::erase_if(recent_, [&](std::size_t e) { return now - events_[e].end_s > spec_.side_push_within_s + eps_s; });
  for (std::size_t r : side_pushers) {
    for (auto& [box, l] : open_)
      if (l.robots.count(r)) {
        l.side_push = true;
        if (l.event >= 0) events_[static_cast<std::size_t>(l.event)].side_push = true;
      }
    for (std::size_t e : recent_)
      if (std::binary_search(events_[e].robots.begin(), events_[e].robots.end(), r)) events_[e].side_push = true;
  }
  counted_now_.clear();
  for (const auto& c : found)
    if (open_.at(c.box).event >= 0) counted_now_.push_back(c);
}

void line_watch::finish() {
  for (auto& [box, l] : open_) close(l);
  open_.clear();
  counted_now_.clear();
}

long line_watch::side_push_events() const {
  return static_cast<long>(std::count_if(events_.begin(), events_.end(), [](const line_event& e) { return e.side_push; }));
}

double line_watch::held_s() const {
  double s = 0;
  for (const auto& e : events_) s += e.end_s - e.start_s;
  return s;
}

}  // namespace sbs::sim
