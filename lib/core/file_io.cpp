#include "core/file_io.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>

namespace ibr {

namespace fs = std::filesystem;
namespace {

std::string errno_text() {
  return std::strerror(errno);
}

fs::path temp_path_for(const fs::path& path) {
  fs::path dir = path.parent_path();
  std::string name(".");
  name.append(path.stem().string());
  name.append(".tmp");
  name.append(std::to_string(::getpid()));
  name.append(path.extension().string());
  return dir.empty() ? fs::path(name) : dir / name;
}

// The temporary files of writes in progress, for the signal handler: fixed slots, so the
// handler reads them without locks or allocation. A write that finds no free slot (more than
// kTempSlots at once, or a path longer than the slot) is simply not cleaned up on a signal.
constexpr int kTempSlots = 8;
struct TempSlot {
  std::atomic<bool> claimed{false};
  std::atomic<bool> ready{false};
  char path[4096];
};
TempSlot g_temp_slots[kTempSlots];

int register_temp(const fs::path& tmp) {
  const std::string& p = tmp.native();
  if (p.size() >= sizeof g_temp_slots[0].path) return -1;
  for (int k = 0; k < kTempSlots; ++k) {
    bool expected = false;
    if (g_temp_slots[k].claimed.compare_exchange_strong(expected, true)) {
      std::memcpy(g_temp_slots[k].path, p.c_str(), p.size() + 1);
      g_temp_slots[k].ready.store(true);
      return k;
    }
  }
  return -1;
}

void unregister_temp(int slot) {
  if (slot < 0) return;
  g_temp_slots[slot].ready.store(false);
  g_temp_slots[slot].claimed.store(false);
}

// SIGINT, SIGTERM, SIGHUP: remove the temporary files of the writes in progress, then die of
// the signal as if no handler were installed (async-signal-safe: unlink, signal, raise).
extern "C" void remove_temps_and_reraise(int sig) {
  for (TempSlot& s : g_temp_slots) {
    if (s.ready.load()) ::unlink(s.path);
  }
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

// A leftover of an earlier write of the same target, ".<stem>.tmp<PID><ext>", whose writer
// process no longer exists (it was killed by SIGKILL, crashed, or the machine went down), is
// removed before a new write; the PID in the name tells it from a write in progress.
void remove_stale_temps(const fs::path& path) {
  fs::path dir = path.parent_path();
  if (dir.empty()) dir = ".";
  std::string prefix(".");  // (not "." + ...: g++ 12 warns wrongly, -Wrestrict)
  prefix.append(path.stem().string());
  prefix.append(".tmp");
  const std::string ext = path.extension().string();
  std::error_code ec;
  fs::directory_iterator it(dir, ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= prefix.size() + ext.size() || !name.starts_with(prefix) ||
        !name.ends_with(ext)) {
      continue;
    }
    const std::string digits = name.substr(prefix.size(), name.size() - prefix.size() - ext.size());
    if (digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) {
      continue;
    }
    if (!process_ended(std::stol(digits))) continue;
    std::error_code rm;
    fs::remove(it->path(), rm);
  }
}

// Flushes a written file to the disk, so the rename never publishes a file whose data a
// crash could still lose.
Status sync_file(const fs::path& tmp, const fs::path& path) {
  int fd = ::open(tmp.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return fail(path.string() + ": cannot write: " + errno_text());
  if (::fsync(fd) != 0) {
    std::string why = errno_text();
    ::close(fd);
    return fail(path.string() + ": cannot write: " + why);
  }
  ::close(fd);
  return {};
}

}  // namespace

void remove_temp_files_on_signals() {
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction old {};
    // A signal the caller's parent ignores (nohup, a background job's SIGINT) stays ignored.
    if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    struct sigaction sa {};
    sa.sa_handler = remove_temps_and_reraise;
    sigemptyset(&sa.sa_mask);
    ::sigaction(sig, &sa, nullptr);
  }
}

Result<std::string> read_text_file(const fs::path& path, std::size_t max_bytes) {
  if (path == "-") {
    std::string text;
    char buf[65536];
    while (std::cin.read(buf, sizeof buf) || std::cin.gcount() > 0) {
      text.append(buf, static_cast<std::size_t>(std::cin.gcount()));
      if (text.size() > max_bytes)
        return fail("standard input: larger than " + std::to_string(max_bytes) + " bytes");
    }
    return text;
  }
  std::error_code ec;
  if (!fs::exists(path, ec)) return fail(path.string() + ": no such file");
  if (fs::is_directory(path, ec)) return fail(path.string() + ": is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(path.string() + ": cannot open: " + errno_text());
  auto size = fs::file_size(path, ec);
  if (!ec && size > max_bytes) {
    return fail(path.string() + ": larger than " + std::to_string(max_bytes) + " bytes");
  }
  // The size read at once, then whatever follows (a file that grew, or one with no size) in
  // growing blocks; a byte at a time through the stream buffer was 2% of a camera path shard.
  std::string text(ec ? 0 : std::size_t(size), '\0');
  in.read(text.data(), std::streamsize(text.size()));
  std::size_t got = std::size_t(in.gcount());
  while (in && got == text.size() && got <= max_bytes) {
    text.resize(std::max<std::size_t>(2 * text.size(), 65536));
    in.read(text.data() + got, std::streamsize(text.size() - got));
    got += std::size_t(in.gcount());
  }
  if (in.bad()) return fail(path.string() + ": read error");
  if (got > max_bytes)
    return fail(path.string() + ": larger than " + std::to_string(max_bytes) + " bytes");
  text.resize(got);
  return text;
}

bool process_ended(long pid) {
  if (pid <= 0 || pid == ::getpid()) return false;
  return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

Status check_writable_target(const fs::path& path) {
  if (path == "-") return {};
  fs::path dir = path.parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    return fail(path.string() + ": cannot write: folder does not exist");
  if (::access(dir.c_str(), W_OK) != 0)
    return fail(path.string() + ": cannot write: " + errno_text());
  if (fs::is_directory(path, ec)) return fail(path.string() + ": cannot write: is a folder");
  return {};
}

Status write_atomically(const fs::path& path,
                        const std::function<Status(const fs::path&)>& write_to) {
  IBR_CHECK(check_writable_target(path));
  remove_stale_temps(path);
  fs::path tmp = temp_path_for(path);
  const int slot = register_temp(tmp);
  Status s = write_to(tmp);
  if (s) s = sync_file(tmp, path);
  std::error_code ec;
  if (!s) {
    fs::remove(tmp, ec);
    unregister_temp(slot);
    return s;
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    unregister_temp(slot);
    return fail(path.string() + ": cannot write: " + ec.message());
  }
  unregister_temp(slot);
  return {};
}

Status write_file_atomic(const fs::path& path, std::string_view bytes) {
  if (path == "-") {
    std::cout.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    std::cout.flush();
    if (!std::cout) return fail("standard output: write error");
    return {};
  }
  return write_atomically(path, [&](const fs::path& tmp) -> Status {
    int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) return fail(path.string() + ": cannot write: " + errno_text());
    std::size_t done = 0;
    while (done < bytes.size()) {
      ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
      if (n < 0) {
        if (errno == EINTR) continue;
        std::string why = errno_text();
        ::close(fd);
        return fail(path.string() + ": cannot write: " + why);
      }
      done += static_cast<std::size_t>(n);
    }
    if (::fsync(fd) != 0 || ::close(fd) != 0) {
      return fail(path.string() + ": cannot write: " + errno_text());
    }
    return {};
  });
}

std::string relative_to(const fs::path& target, const fs::path& base_dir) {
  fs::path t = fs::absolute(target).lexically_normal();
  fs::path b = fs::absolute(base_dir.empty() ? fs::path(".") : base_dir).lexically_normal();
  fs::path rel = t.lexically_relative(b);
  if (rel.empty()) rel = t;
  return rel.generic_string();
}

}  // namespace ibr
