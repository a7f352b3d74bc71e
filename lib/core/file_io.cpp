#include "core/file_io.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>

namespace ibr {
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

}  // namespace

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
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return fail(path.string() + ": read error");
  return text;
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
  fs::path tmp = temp_path_for(path);
  Status s = write_to(tmp);
  std::error_code ec;
  if (!s) {
    fs::remove(tmp, ec);
    return s;
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    return fail(path.string() + ": cannot write: " + ec.message());
  }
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
