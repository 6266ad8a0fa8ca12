// The CI share of fuzzing, built with the normal compiler (no clang, no second build tree):
// every file of the fixed corpus (fuzz/corpus/, rules/, tests/golden/, given as directories
// or files) goes through the libFuzzer target's body once, then a bounded number of mutants
// of them, drawn with a fixed seed, so every run tries exactly the same inputs. A crash, an
// abort of the target's checks (fmt not idempotent, fmt changing whether a file compiles), an
// uncaught exception or an input taking longer than --input-timeout seconds fails the run;
// the offending input is written to fuzz-failure.sbs in the working directory first.
// Coverage-guided fuzzing with AddressSanitizer is script/fuzz (docs/lint.md, "Fuzzing").
//
// Usage: sbs_fuzz_lint_replay [--mutants N] [--seed S] [--input-timeout SECONDS] PATH...
#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

std::string current;  // the input under test, saved when something goes wrong

void save_current() {
  std::ofstream("fuzz-failure.sbs", std::ios::binary) << current;
}

[[noreturn]] void fail(const char* why) {
  save_current();
  std::fprintf(stderr, "fuzz replay: %s; the input is in fuzz-failure.sbs (%zu bytes)\n", why, current.size());
  std::_Exit(1);
}

extern "C" void on_signal(int sig) {
  // Only async-signal-safe calls: write the input, then exit.
  int fd = ::open("fuzz-failure.sbs", O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd >= 0) {
    std::size_t off = 0;
    while (off < current.size()) {
      auto n = ::write(fd, current.data() + off, current.size() - off);
      if (n <= 0) break;
      off += static_cast<std::size_t>(n);
    }
    ::close(fd);
  }
  const char* msg = sig == SIGALRM ? "fuzz replay: an input took too long; it is in fuzz-failure.sbs\n"
                                   : "fuzz replay: crashed (signal); the input is in fuzz-failure.sbs\n";
  auto n = ::write(2, msg, std::strlen(msg));
  (void)n;
  ::_exit(1);
}

void run_one(const std::string& input, unsigned timeout_s) {
  current = input;
  ::alarm(timeout_s);
  try {
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(input.data()), input.size());
  } catch (const std::exception& e) {
    std::string why = std::string("uncaught exception: ") + e.what();
    fail(why.c_str());
  } catch (...) {
    fail("uncaught exception of an unknown type");
  }
  ::alarm(0);
}

// Words of the language and pieces that make parsers and analyses take other paths.
const char* const dictionary[] = {
    " and ", " or ", "not ", "(", ")", " -> ", " then ", "{\n", "}\n", " = ", "if ", ": ", ",", "\n",
    "never ", "extends ", "initial ", "default ", "sbs ", "states {\n", "actions {\n", "situations {\n",
    "sensors {\n", "recognizer {\n", "object(", "light(", "robot(", "robot-leaving(", "no-light",
    "no-rotation", "M", "T", "B-", "0", "1", "7", "8", "1e308", "-1", "100 ms", "300 s", "90 deg",
    "60 mm/s", "stop()", "turn(", "drive(", " for ", "#", "\"", "\t", "\r\n", "\xc3\xa9", "\xf0\x9f\xa4\x96",
};

std::string mutate(const std::vector<std::string>& pool, std::mt19937_64& rng) {
  std::string s = pool[rng() % pool.size()];
  int edits = 1 + static_cast<int>(rng() % 8);
  for (int k = 0; k < edits; ++k) {
    std::size_t at = s.empty() ? 0 : rng() % (s.size() + 1);
    switch (rng() % 7) {
      case 0:  // flip a byte
        if (!s.empty()) s[std::min(at, s.size() - 1)] ^= static_cast<char>(1u << (rng() % 8));
        break;
      case 1: {  // delete a run
        std::size_t n = 1 + rng() % 16;
        if (at < s.size()) s.erase(at, n);
        break;
      }
      case 2:  // insert a word
        s.insert(at, dictionary[rng() % (sizeof dictionary / sizeof *dictionary)]);
        break;
      case 3: {  // duplicate a line
        auto b = s.rfind('\n', at == 0 ? 0 : at - 1);
        b = b == std::string::npos ? 0 : b + 1;
        auto e = s.find('\n', at);
        e = e == std::string::npos ? s.size() : e + 1;
        if (b < e) s.insert(e, s.substr(b, e - b));
        break;
      }
      case 4:  // truncate
        s.resize(at);
        break;
      case 5: {  // splice in a piece of another file
        auto& o = pool[rng() % pool.size()];
        if (!o.empty()) {
          std::size_t from = rng() % o.size();
          s.insert(at, o.substr(from, 1 + rng() % 200));
        }
        break;
      }
      default: {  // swap two lines' worth of text
        if (s.size() > 2) {
          std::size_t a = rng() % s.size(), b = rng() % s.size();
          std::swap(s[a], s[b]);
        }
        break;
      }
    }
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t mutants = 2000;
  std::uint64_t seed = 1;
  unsigned timeout_s = 60;
  std::vector<std::filesystem::path> paths;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&](const char* flag) -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "fuzz replay: %s needs a value\n", flag);
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--mutants") mutants = std::strtoull(value("--mutants").c_str(), nullptr, 10);
    else if (a == "--seed") seed = std::strtoull(value("--seed").c_str(), nullptr, 10);
    else if (a == "--input-timeout") timeout_s = static_cast<unsigned>(std::strtoul(value("--input-timeout").c_str(), nullptr, 10));
    else paths.push_back(a);
  }
  std::vector<std::filesystem::path> files;
  for (auto& p : paths) {
    std::error_code ec;
    if (std::filesystem::is_directory(p, ec)) {
      for (auto& e : std::filesystem::recursive_directory_iterator(p))
        if (e.is_regular_file()) files.push_back(e.path());
    } else if (std::filesystem::is_regular_file(p, ec)) {
      files.push_back(p);
    } else {
      std::fprintf(stderr, "fuzz replay: %s: no such file or directory\n", p.c_str());
      return 2;
    }
  }
  std::sort(files.begin(), files.end());  // the same order, so the same mutants, every run
  std::vector<std::string> pool;
  for (auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    pool.push_back(ss.str());
  }
  if (pool.empty()) {
    std::fprintf(stderr, "fuzz replay: no input files\n");
    return 2;
  }
  for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGALRM}) ::signal(sig, on_signal);
  std::set_terminate([] { fail("std::terminate"); });
  auto t0 = std::chrono::steady_clock::now();
  for (auto& s : pool) run_one(s, timeout_s);
  std::mt19937_64 rng(seed);
  for (std::size_t k = 0; k < mutants; ++k) run_one(mutate(pool, rng), timeout_s);
  double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("fuzz replay: %zu corpus files and %zu mutants (seed %llu) passed in %.1f s\n", pool.size(), mutants,
              static_cast<unsigned long long>(seed), secs);
  return 0;
}
