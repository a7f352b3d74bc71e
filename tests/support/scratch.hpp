// Scratch folders for tests. ctest runs every GoogleTest case as its own process, two at a
// time in CI, so two cases of one suite may build their fixtures at once: each process gets
// its own folder (scratch/NAME.PID under the test's working directory), removed at exit.
#pragma once

#include <filesystem>
#include <string>

namespace ibr::testdata {

std::filesystem::path scratch(const std::string& name);

}  // namespace ibr::testdata
