#include "trace_csv.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "run_coverage.hpp"

namespace sbs {

trace_csv::trace_csv(std::string_view csv, const model& m, const std::string& file,
                     std::initializer_list<const char*> required)
    : reader_(csv), m_(m), file_(file) {
  if (!read()) {
    empty_ = true;
    return;
  }
  columns_ = cells_.size();
  for (std::size_t c = 0; c < cells_.size(); ++c) {
    col_.emplace(cells_[c], c);
    if (int s = m.find_state(cells_[c]); s >= 0) state_cols_.emplace_back(c, s);
  }
  for (const char* need : required)
    if (!col_.count(need)) throw coverage_error(fmt::format("{}:1: not a trace: no '{}' column", file, need));
  for (std::size_t i = 0; i < m.states.size(); ++i)
    if (std::none_of(state_cols_.begin(), state_cols_.end(), [&](auto& c) { return c.second == static_cast<int>(i); }))
      throw coverage_error(fmt::format("{}:1: no column for state '{}' of {}: not a trace of these rules", file,
                                       m.states[i].name, m.file));
}

bool trace_csv::read() {
  try {
    return reader_.next(cells_);
  } catch (const csv_error& e) {
    throw coverage_error(fmt::format("{}:{}: not CSV: {}", file_, e.line, e.what()));
  }
}

bool trace_csv::next() {
  if (empty_ || !read()) return false;
  if (cells_.size() != columns_) fail(fmt::format("{} fields, the header has {}", cells_.size(), columns_));
  return true;
}

std::size_t trace_csv::column(std::string_view name) const {
  auto it = col_.find(name);
  return it == col_.end() ? std::string::npos : it->second;
}

state_vector trace_csv::states() const {
  state_vector s = 0;
  for (auto [c, i] : state_cols_) {
    const std::string& v = cells_[c];
    if (v == "1") s |= state_vector{1} << i;
    else if (v != "0" && !v.empty())
      fail(fmt::format("state column '{}' is '{}', not 0 or 1", m_.states[static_cast<std::size_t>(i)].name, v));
  }
  return s;
}

void trace_csv::fail(const std::string& what) const {
  throw coverage_error(fmt::format("{}:{}: {}", file_, line(), what));
}

}  // namespace sbs
