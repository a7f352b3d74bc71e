#!/usr/bin/env bash
# check-install.sh MODE ...: the installed layout (cmake/install.cmake), tested from outside the
# build tree.
#   install CMAKE BUILD_DIR PREFIX   cmake --install BUILD_DIR --prefix PREFIX, into an empty
#                                    PREFIX (the fixture of the other modes)
#   tools PREFIX                     every tool and man page installed, --version, and a scene
#                                    with a PPM color image read by an installed tool: the
#                                    OpenImageIO plugin is loaded from PREFIX/lib/ibr/
#   man PREFIX                       MANPATH=PREFIX/share/man man -w finds each page (77: no man)
#   cmake PREFIX CMAKE CXX           a program built with find_package(ibr) (ibr::ibr, ibr::state)
#   pkgconfig PREFIX CXX             a program built with pkg-config's flags for ibr
set -uo pipefail
# shellcheck source=lib.sh
source "$(dirname "$0")/lib.sh"
mode=${1:?usage: check-install.sh MODE ...}
shift
unset IBR_OIIO_PLUGIN

# The consumer program: one library function (base64 of the state's masks) and the version.
write_consumer() {
  cat >"$1/app.cpp" <<'CPP'
#include <iostream>

#include "ibr/version.hpp"
#include "state/mask.hpp"

int main() {
  std::cout << ibr::to_base64("ibr") << " " << IBR_VERSION << "\n";
  return 0;
}
CPP
}
# check_consumer PROGRAM PREFIX: it prints "aWJy <the installed version>".
check_consumer() {
  local version
  version=$(sed -nE 's/^#define IBR_VERSION "(.*)"$/\1/p' "$2/include/ibr/version.hpp")
  [[ -n $version ]] || fail "$2/include/ibr/version.hpp: no IBR_VERSION"
  run_capture "$scratch" "$1"
  expect_rc 0 "$scratch" "$1"
  [[ $(<"$scratch/stdout") == "aWJy $version" ]] || { show "$scratch" >&2; fail "$1: unexpected output"; }
}

case $mode in
  install)
    cmake=$1 build=$2 prefix=$3
    rm -rf -- "$prefix"
    "$cmake" --install "$build" --prefix "$prefix" >"$build/install-test.log" 2>&1 ||
      { cat "$build/install-test.log" >&2; fail "cmake --install $build --prefix $prefix failed"; }
    echo "ok: installed into $prefix"
    ;;
  tools)
    prefix=$(realpath "$1")
    new_scratch
    shopt -s nullglob
    pages=("$prefix"/share/man/man1/ibr-*.1)
    tools=("$prefix"/bin/ibr-*)
    ((${#tools[@]} >= 12)) || fail "$prefix/bin: ${#tools[@]} tools, expected 12 or more"
    ((${#pages[@]} == ${#tools[@]})) || fail "${#tools[@]} tools but ${#pages[@]} man pages installed"
    for t in "${tools[@]}"; do
      name=$(basename "$t")
      [[ -x $t ]] || fail "$t: not executable"
      [[ -f $prefix/share/man/man1/$name.1 ]] || fail "$name: no man page installed"
      run_capture "$scratch" "$t" --version
      expect_rc 0 "$scratch" "$name --version"
      [[ $(<"$scratch/stdout") =~ ^$name\ [0-9]+\.[0-9]+\.[0-9]+$ ]] ||
        { show "$scratch" >&2; fail "$name --version: unexpected output"; }
    done
    for f in lib/ibr/ibr_oiio.so share/doc/ibr/README.md share/doc/ibr/docs/design.md \
             share/doc/ibr/docs/state.md share/doc/ibr/docs/img/point.png; do
      [[ -f $prefix/$f ]] || fail "$prefix/$f: not installed"
    done
    # A scene whose color image is a PPM (neither PNG nor EXR): reading it needs the plugin,
    # which must come from the installed layout (the build tree's would work too, so the
    # dynamic loader's log says which file was loaded).
    run_capture "$scratch" "$prefix/bin/ibr-synth" teapot -o "$scratch/scene" --views 1 --size 32x24 -q
    expect_rc 0 "$scratch" "ibr-synth teapot"
    { printf 'P6\n32 24\n255\n'; printf '%*s' $((32 * 24 * 3)) '' | tr ' ' '\200'; } >"$scratch/scene/ref0.ppm"
    sed -i 's/"ref0\.png"/"ref0.ppm"/' "$scratch/scene/scene.json"
    grep -q '"ref0.ppm"' "$scratch/scene/scene.json" || fail "scene.json: no ref0.png to replace"
    LD_DEBUG=files run_capture "$scratch" "$prefix/bin/ibr-info" -s "$scratch/scene/scene.json" \
      --sheet "$scratch/sheet.png"
    expect_rc 0 "$scratch" "installed ibr-info --sheet on a PPM scene"
    [[ -s $scratch/sheet.png ]] || fail "ibr-info wrote no sheet"
    grep -qF "$prefix/lib/ibr/ibr_oiio.so" "$scratch/stderr" ||
      { grep 'ibr_oiio' "$scratch/stderr" >&2; fail "the plugin was not loaded from $prefix/lib/ibr/"; }
    # $IBR_OIIO_PLUGIN, read by the tools (the library reads no environment), is the only place
    # tried when set: a missing file is the error, naming it.
    IBR_OIIO_PLUGIN=$scratch/none/ibr_oiio.so run_capture "$scratch" "$prefix/bin/ibr-info" \
      -s "$scratch/scene/scene.json" --sheet "$scratch/sheet2.png"
    expect_rc 1 "$scratch" "ibr-info --sheet with a missing IBR_OIIO_PLUGIN"
    grep -qF "$scratch/none/ibr_oiio.so" "$scratch/stderr" ||
      { show "$scratch" >&2; fail "a missing IBR_OIIO_PLUGIN is not named"; }
    [[ ! -e $scratch/sheet2.png ]] || fail "a failed ibr-info wrote its sheet"
    echo "ok: ${#tools[@]} tools and man pages installed; the plugin loads from $prefix/lib/ibr"
    ;;
  man)
    prefix=$(realpath "$1")
    command -v man >/dev/null || { echo "skipped: man not found"; exit 77; }
    n=0
    for page in "$prefix"/share/man/man1/ibr-*.1; do
      name=$(basename "$page" .1)
      found=$(MANPATH=$prefix/share/man man -w "$name" 2>&1) || fail "man -w $name: $found"
      [[ $found == "$page" ]] || fail "man -w $name: $found, expected $page"
      n=$((n + 1))
    done
    ((n >= 12)) || fail "$prefix/share/man/man1: $n pages"
    echo "ok: MANPATH=$prefix/share/man: man -w finds $n pages"
    ;;
  cmake)
    prefix=$(realpath "$1") cmake=$2 cxx=$3
    new_scratch
    mkdir "$scratch/app"
    write_consumer "$scratch/app"
    cat >"$scratch/app/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.25)
project(ibr_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 23)
find_package(ibr 0.1 REQUIRED)
add_executable(app_all app.cpp)
target_link_libraries(app_all PRIVATE ibr::ibr)
add_executable(app_state app.cpp)
target_link_libraries(app_state PRIVATE ibr::state)
CMAKE
    "$cmake" -S "$scratch/app" -B "$scratch/build" -DCMAKE_PREFIX_PATH="$prefix" \
      -DCMAKE_CXX_COMPILER="$cxx" >"$scratch/log" 2>&1 || { cat "$scratch/log" >&2; fail "configure with find_package(ibr)"; }
    "$cmake" --build "$scratch/build" >>"$scratch/log" 2>&1 || { cat "$scratch/log" >&2; fail "build against ibr::ibr"; }
    check_consumer "$scratch/build/app_all" "$prefix"
    check_consumer "$scratch/build/app_state" "$prefix"
    echo "ok: find_package(ibr): ibr::ibr and ibr::state link and run"
    ;;
  pkgconfig)
    prefix=$(realpath "$1") cxx=$2
    command -v pkg-config >/dev/null || { echo "skipped: pkg-config not found"; exit 77; }
    new_scratch
    write_consumer "$scratch"
    pc=$(ls "$prefix"/lib*/pkgconfig/ibr.pc 2>/dev/null | head -1)
    [[ -n $pc ]] || fail "$prefix: no ibr.pc installed"
    flags=$(PKG_CONFIG_PATH=$(dirname "$pc") pkg-config --cflags --libs ibr) || fail "pkg-config ibr failed"
    # shellcheck disable=SC2086
    "$cxx" -std=c++23 "$scratch/app.cpp" $flags -o "$scratch/app" 2>"$scratch/log" ||
      { cat "$scratch/log" >&2; fail "build with \$(pkg-config --cflags --libs ibr): $flags"; }
    check_consumer "$scratch/app" "$prefix"
    echo "ok: pkg-config ibr: $flags"
    ;;
  *) fail "unknown mode $mode" ;;
esac
