#include "cubes.hpp"

#include <algorithm>

namespace sbs {

namespace {
struct dnf {
  const expr& e;
  std::size_t max;
  bool overflow = false;

  std::vector<cube> of(int i, bool neg) {
    if (overflow) return {};
    auto& n = e.nodes[static_cast<size_t>(i)];
    switch (n.kind) {
      case expr::op::var: {
        state_vector bit = state_vector{1} << n.var;
        return {cube{bit, neg ? 0 : bit}};
      }
      case expr::op::not_: return of(n.lhs, !neg);
      case expr::op::and_:
      case expr::op::or_: {
        bool conj = (n.kind == expr::op::and_) != neg;
        auto l = of(n.lhs, neg);
        auto r = of(n.rhs, neg);
        if (!conj) {
          l.insert(l.end(), r.begin(), r.end());
          return check(std::move(l));
        }
        std::vector<cube> p;
        for (auto& a : l)
          for (auto& b : r) {
            state_vector common = a.mask & b.mask;
            if ((a.value & common) != (b.value & common)) continue;  // x and not x
            p.push_back({a.mask | b.mask, a.value | b.value});
            if (p.size() > max) {
              overflow = true;
              return {};
            }
          }
        return check(std::move(p));
      }
    }
    return {};
  }

  std::vector<cube> check(std::vector<cube> v) {
    std::sort(v.begin(), v.end(), [](const cube& a, const cube& b) {
      return a.mask != b.mask ? a.mask < b.mask : a.value < b.value;
    });
    v.erase(std::unique(v.begin(), v.end()), v.end());
    if (v.size() > max) overflow = true;
    return v;
  }
};
}  // namespace

std::optional<std::vector<cube>> to_cubes(const expr& e, std::size_t max_cubes) {
  if (e.root < 0) return std::vector<cube>{};
  dnf d{e, max_cubes};
  auto r = d.of(e.root, false);
  if (d.overflow) return std::nullopt;
  return r;
}

std::vector<cube> subtract(const cube& a, const cube& b) {
  state_vector common = a.mask & b.mask;
  if ((a.value & common) != (b.value & common)) return {a};  // disjoint
  std::vector<cube> out;
  cube rest = a;
  state_vector free = b.mask & ~a.mask;
  while (free) {
    state_vector bit = free & (~free + 1);
    free &= free - 1;
    out.push_back({rest.mask | bit, rest.value | (~b.value & bit)});
    rest.mask |= bit;
    rest.value |= b.value & bit;
  }
  return out;  // `rest` is inside b
}

std::vector<cube> subtract(const std::vector<cube>& a, const cube& b, std::size_t max) {
  std::vector<cube> out;
  for (auto& c : a) {
    auto d = subtract(c, b);
    out.insert(out.end(), d.begin(), d.end());
    if (out.size() > max) break;
  }
  return out;
}

std::vector<cube> make_disjoint(const std::vector<cube>& cubes, std::size_t max) {
  std::vector<cube> out;
  for (auto& c : cubes) {
    std::vector<cube> pieces{c};
    for (auto& o : out) {
      pieces = subtract(pieces, o, max);
      if (pieces.empty()) break;
    }
    out.insert(out.end(), pieces.begin(), pieces.end());
    if (out.size() > max) break;
  }
  return out;
}

void merge_adjacent(std::vector<cube>& cubes) {
  bool changed = true;
  while (changed && cubes.size() < 5000) {
    changed = false;
    for (size_t i = 0; i < cubes.size() && !changed; ++i)
      for (size_t j = i + 1; j < cubes.size() && !changed; ++j) {
        auto& a = cubes[i];
        auto& b = cubes[j];
        if (a.mask != b.mask) continue;
        state_vector diff = a.value ^ b.value;
        if (diff && !(diff & (diff - 1))) {
          a = {a.mask & ~diff, a.value & ~diff};
          cubes.erase(cubes.begin() + static_cast<std::ptrdiff_t>(j));
          changed = true;
        }
      }
  }
}

}  // namespace sbs
