// Whole-file reads of any size. Atomic writes under faults: a failed write keeps the previous file
// and leaves no temporary file; SIGTERM during a write removes its temporary file; a leftover of a
// killed writer is removed by the next write of the same target; the file-size limit is an error,
// not a truncated file.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "core/file_io.hpp"
#include "core/image.hpp"
#include "support/scratch.hpp"

namespace ibr {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  static const fs::path d = testdata::scratch("file_io");
  fs::create_directories(d / name);
  return d / name;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void put(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}

std::set<std::string> names_in(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

// The PID of a process that has exited and been reaped (so no process has it, barring reuse).
pid_t dead_pid() {
  pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return pid;
}

// Runs `body` in a child process; returns its wait status.
template <class F>
int in_child(F body) {
  std::fflush(nullptr);
  pid_t pid = ::fork();
  if (pid == 0) {
    body();
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

// Whole files of any size, a file whose size says nothing (/proc's are 0 bytes long), and the
// limit: one byte over it is refused.
TEST(FileIo, ReadTextFileReadsWholeFilesAndKeepsItsLimit) {
  const fs::path dir = scratch("read");
  for (std::size_t n : {0u, 1u, 65535u, 65536u, 65537u, 300001u}) {
    std::string bytes(n, '\0');
    for (std::size_t k = 0; k < n; ++k) bytes[k] = char((k * 2654435761u) >> 24);
    put(dir / "f", bytes);
    auto got = read_text_file(dir / "f", 1 << 20);
    ASSERT_TRUE(got) << got.error().message;
    EXPECT_EQ(*got, bytes) << n;
    auto over = read_text_file(dir / "f", n == 0 ? 0 : n - 1);
    EXPECT_EQ(bool(over), n == 0) << n;
  }
  auto status = read_text_file("/proc/self/status", 1 << 20);
  ASSERT_TRUE(status) << status.error().message;
  EXPECT_NE(status->find("Name:"), std::string::npos);
  EXPECT_EQ(status->find('\0'), std::string::npos);
}

TEST(FileIo, FailedWriteKeepsThePreviousFileAndLeavesNoTemporary) {
  const fs::path dir = scratch("failed");
  const fs::path out = dir / "out.json";
  ASSERT_TRUE(write_file_atomic(out, "previous\n"));
  fs::path seen;
  Status s = write_atomically(out, [&](const fs::path& tmp) -> Status {
    seen = tmp;
    put(tmp, "half a fi");
    return fail("disk on fire");
  });
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().message, "disk on fire");
  EXPECT_EQ(seen.filename().string(), ".out.tmp" + std::to_string(::getpid()) + ".json");
  EXPECT_EQ(slurp(out), "previous\n");
  EXPECT_EQ(names_in(dir), std::set<std::string>{"out.json"});
}

TEST(FileIo, NextWriteRemovesTheLeftoverOfAKilledWriter) {
  const fs::path dir = scratch("stale");
  const fs::path out = dir / "out.json";
  ASSERT_TRUE(write_file_atomic(out, "previous\n"));
  const std::string dead = std::to_string(dead_pid());
  const std::string alive = std::to_string(::getppid());
  // The leftover of a dead writer of out.json goes; a live writer's temporary file, another
  // target's (other stem or extension) and files that only look alike stay.
  const std::set<std::string> kept = {".out.tmp" + alive + ".json",
                                      ".other.tmp" + dead + ".json",
                                      ".out.tmp" + dead + ".png",
                                      ".out.tmp" + dead + "x.json",
                                      ".out.tmp.json",
                                      "out.tmp" + dead + ".json",
                                      ".out.json.tmp" + dead + ".json"};
  put(dir / (".out.tmp" + dead + ".json"), "killed mid-write");
  for (const auto& n : kept) put(dir / n, "x");
  ASSERT_TRUE(write_file_atomic(out, "new\n"));
  EXPECT_EQ(slurp(out), "new\n");
  std::set<std::string> expected = kept;
  expected.insert("out.json");
  EXPECT_EQ(names_in(dir), expected);
}

TEST(FileIo, SigtermDuringAWriteRemovesItsTemporaryFile) {
  const fs::path dir = scratch("sigterm");
  const fs::path out = dir / "out.exr";
  ASSERT_TRUE(write_file_atomic(out, "previous\n"));
  const int status = in_child([&] {
    remove_temp_files_on_signals();
    (void)write_atomically(out, [&](const fs::path& tmp) -> Status {
      put(tmp, "half a fi");
      std::raise(SIGTERM);
      return {};
    });
  });
  ASSERT_TRUE(WIFSIGNALED(status)) << status;
  EXPECT_EQ(WTERMSIG(status), SIGTERM);
  EXPECT_EQ(slurp(out), "previous\n");
  EXPECT_EQ(names_in(dir), std::set<std::string>{"out.exr"});
}

TEST(FileIo, FileSizeLimitIsAnErrorNotATruncatedFile) {
  const fs::path dir = scratch("efbig");
  Image img(256, 256, 3);
  std::uint32_t x = 1;  // noise: compresses to far more than the limit
  for (float& v : img.pixels) v = float((x = x * 1664525u + 1013904223u) >> 8) / float(1 << 24);
  ASSERT_TRUE(write_file_atomic(dir / "out.json", "previous\n"));
  ASSERT_TRUE(write_image(dir / "out.png", Image(2, 2, 3)));
  ASSERT_TRUE(write_image(dir / "out.exr", Image(2, 2, 3)));
  const std::string png = slurp(dir / "out.png"), exr = slurp(dir / "out.exr");
  // In this process (a forked child would hang in OpenEXR's thread pool): the soft limit
  // only, so it can be raised back.
  auto old_handler = std::signal(SIGXFSZ, SIG_IGN);  // as the tools do: write() fails, EFBIG
  rlimit saved{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
  rlimit lim = saved;
  lim.rlim_cur = 16384;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &lim), 0);
  Status j = write_file_atomic(dir / "out.json", std::string(100000, 'x'));
  // OpenImageIO's PNG writer alone would ignore the failed write and succeed.
  Status p = write_image(dir / "out.png", img);
  Status e = write_image(dir / "out.exr", img);
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &saved), 0);
  std::signal(SIGXFSZ, old_handler);
  ASSERT_FALSE(j);
  EXPECT_EQ(j.error().message, (dir / "out.json").string() + ": cannot write: File too large");
  ASSERT_FALSE(p);
  EXPECT_EQ(p.error().message, (dir / "out.png").string() + ": cannot write: File too large");
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error().message, (dir / "out.exr").string() + ": cannot write: File too large");
  EXPECT_EQ(slurp(dir / "out.json"), "previous\n");
  EXPECT_TRUE(slurp(dir / "out.png") == png);
  EXPECT_TRUE(slurp(dir / "out.exr") == exr);
  EXPECT_EQ(names_in(dir), (std::set<std::string>{"out.exr", "out.json", "out.png"}));
}

}  // namespace
}  // namespace ibr
