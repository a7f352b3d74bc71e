// The main of the replay programs (fuzz_<target>_replay in build/): a fuzz target built without
// libFuzzer. Feeds every file named on the command line, and every file in every folder named
// (recursively, in sorted order), to LLVMFuzzerTestOneInput, once each; a folder that does not
// exist is skipped (a target with no regressions has no fuzz/regressions/<target>/). Exit
// status 0 when all ran (a failed property or a crash ends the process), 1 when a file cannot
// be read or no input was found. ctest runs one per target over fuzz/corpus/<target> and
// fuzz/regressions/<target> (fuzz.<target>.replay). A target's LLVMFuzzerInitialize is not
// called: it only moves one-time work out of libFuzzer's per-input timeout, and here nothing is
// timed.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

namespace fs = std::filesystem;

bool replay(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return false;
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // A copy of exactly the input's size, so reading past its end is an error under ASan here too.
  std::vector<std::uint8_t> data(bytes.begin(), bytes.end());
  LLVMFuzzerTestOneInput(data.empty() ? nullptr : data.data(), data.size());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t count = 0;
  for (int a = 1; a < argc; ++a) {
    const fs::path arg(argv[a]);
    std::error_code ec;
    std::vector<fs::path> files;
    if (!fs::exists(arg, ec)) {
      std::printf("replay: %s: absent, skipped\n", arg.c_str());
      continue;
    }
    if (fs::is_directory(arg, ec)) {
      for (const auto& e : fs::recursive_directory_iterator(arg, ec)) {
        if (e.is_regular_file()) files.push_back(e.path());
      }
      std::sort(files.begin(), files.end());
    } else {
      files.push_back(arg);
    }
    for (const fs::path& f : files) {
      if (!replay(f)) {
        std::fprintf(stderr, "replay: cannot read %s\n", f.c_str());
        return 1;
      }
      ++count;
    }
  }
  std::printf("replay: %zu inputs ran\n", count);
  return count > 0 ? 0 : 1;
}
