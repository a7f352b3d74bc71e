#include "support/scratch.hpp"

#include <unistd.h>

#include <cstdlib>
#include <mutex>
#include <set>

namespace ibr::testdata {
namespace {

std::set<std::filesystem::path>& made() {
  static std::set<std::filesystem::path> paths;
  return paths;
}

void remove_all_made() {
  std::error_code ec;
  for (const auto& p : made()) std::filesystem::remove_all(p, ec);
}

}  // namespace

std::filesystem::path scratch(const std::string& name) {
  static std::once_flag once;
  // The set first, then the handler: exit runs the handler before destroying the set.
  std::call_once(once, [] {
    made();
    std::atexit(remove_all_made);
  });
  std::string flat = name;
  for (char& c : flat) c = c == '/' ? '_' : c;
  const std::filesystem::path p =
      std::filesystem::path("scratch") / (flat + "." + std::to_string(::getpid()));
  std::filesystem::create_directories(p);
  made().insert(p);
  return p;
}

}  // namespace ibr::testdata
