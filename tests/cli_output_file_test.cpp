// lang/output_file: every write, flush and close checked; a temporary beside the file, renamed
// over it only on commit; no partial file under the final name.
#include <doctest/doctest.h>

#include <unistd.h>

#include <filesystem>
#include <functional>
#include <fstream>
#include <sstream>

#include "lang/output_file.hpp"

namespace fs = std::filesystem;
using sbs::output_error;
using sbs::output_file;

namespace {
fs::path dir() {
  static const fs::path d = [] {
    auto p = fs::temp_directory_path() / ("sbs_output_file_" + std::to_string(::getpid()));
    fs::remove_all(p);
    fs::create_directories(p);
    return p;
  }();
  return d;
}
std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
std::size_t entries() { return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir()), fs::directory_iterator())); }
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const output_error& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST_CASE("the old file stays until commit, then is replaced whole") {
  auto p = dir() / "a.txt";
  std::ofstream(p) << "old";
  {
    output_file f(p.string());
    f.stream() << std::string(200000, 'x');  // more than the buffer: bytes reach the temporary
    CHECK(slurp(p) == "old");
    CHECK(entries() == 2);  // a.txt and the temporary beside it
    f.commit();
  }
  CHECK(slurp(p) == std::string(200000, 'x'));
  CHECK(entries() == 1);
}

TEST_CASE("without commit (an error, an exception) no file appears and the temporary goes") {
  auto p = dir() / "b.txt";
  {
    output_file f(p.string());
    f.stream() << "partial";
  }
  CHECK_FALSE(fs::exists(p));
  for (auto& e : fs::directory_iterator(dir())) CHECK(e.path().filename().string().find(".tmp-") == std::string::npos);
}

TEST_CASE("a full disk is seen on write or flush, naming the file and the reason") {
  auto e = error_of([] {
    output_file f("/dev/full");
    f.stream() << "x";
    f.commit();
  });
  CHECK(e == "cannot write `/dev/full`: No space left on device");
  auto big = error_of([] {
    output_file f("/dev/full");
    f.stream() << std::string(200000, 'x');
    f.check();  // seen before commit, so a long run can stop at once
  });
  CHECK(big == "cannot write `/dev/full`: No space left on device");
}

TEST_CASE("a path that cannot be created is refused at construction") {
  CHECK(error_of([] { output_file f((dir() / "no/such/c.txt").string()); }) ==
        "cannot write `" + (dir() / "no/such/c.txt").string() + "`: cannot create a file in `" +
            (dir() / "no/such").string() + "`: No such file or directory");
  CHECK(error_of([] { output_file f(dir().string()); }) == "cannot write `" + dir().string() + "`: is a directory");
  CHECK(error_of([] { output_file f(""); }).find("empty file name") != std::string::npos);
}

TEST_CASE("a directory removed during the run: commit fails, naming the file") {
  auto sub = dir() / "gone";
  fs::create_directories(sub);
  auto e = error_of([&] {
    output_file f((sub / "d.txt").string());
    f.stream() << "x";
    fs::remove_all(sub);
    f.commit();
  });
  CHECK(e.find("cannot write `" + (sub / "d.txt").string() + "`: ") == 0);
  fs::remove_all(dir());
}

TEST_CASE("a replaced file keeps its permissions") {
  fs::create_directories(dir());
  auto p = dir() / "perm.txt";
  std::ofstream(p) << "old";
  fs::permissions(p, fs::perms::owner_read | fs::perms::owner_write);
  sbs::write_output_file(p.string(), "new");
  CHECK(fs::status(p).permissions() == (fs::perms::owner_read | fs::perms::owner_write));
  CHECK(slurp(p) == "new");
}

TEST_CASE("write_output_file: the one-call form") {
  auto p = dir() / "e.txt";
  fs::create_directories(dir());
  sbs::write_output_file(p.string(), "hello\n");
  CHECK(slurp(p) == "hello\n");
  CHECK_THROWS_AS(sbs::write_output_file("/dev/full", "x"), output_error);
  fs::remove_all(dir());
}

TEST_CASE("the temporary's name is short: a 255-character final name is written") {
  fs::create_directories(dir());
  const std::string name(255, 'n');
  sbs::write_output_file((dir() / name).string(), "long\n");
  CHECK(slurp(dir() / name) == "long\n");
  CHECK(entries() == 1);
  fs::remove_all(dir());
}

TEST_CASE("a symlink is written through: its target is replaced and the link stays") {
  fs::create_directories(dir() / "real");
  std::ofstream(dir() / "real/t.sbs") << "old";
  fs::create_symlink("real/t.sbs", dir() / "link.sbs");            // relative to its folder
  fs::create_symlink(dir() / "link.sbs", dir() / "link2.sbs");     // a chain of two
  sbs::write_output_file((dir() / "link2.sbs").string(), "new");
  CHECK(fs::is_symlink(fs::symlink_status(dir() / "link.sbs")));
  CHECK(fs::is_symlink(fs::symlink_status(dir() / "link2.sbs")));
  CHECK(slurp(dir() / "real/t.sbs") == "new");
  CHECK(entries() == 3);  // real/, link.sbs, link2.sbs: no temporary left
  fs::remove_all(dir());
}
