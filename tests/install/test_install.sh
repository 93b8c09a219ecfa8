#!/usr/bin/env bash
# `cmake --install` into a temporary prefix, then, from there: a consumer project found by
# find_package(mien) and one built with pkg-config both run and find the shipped files of the
# installation (not of this source tree), the tools run from the prefix with --version, and
# `man` reads their pages. The prefix is then moved: the tools still find their models.
# usage: test_install.sh BUILD_DIR SOURCE_DIR
set -u
build=$1
src=$2
source "$src/tests/cli/lib.sh"
prefix=$work/prefix
if cmake --install "$build" --prefix "$prefix" >"$work/install.log" 2>&1; then ok; else
  fail "cmake --install"; cat "$work/install.log"; fi
for f in bin/mien-asm-fit bin/mien-portrait share/mien/models/asm_helen68.yml \
  share/mien/models/schemes/ibug68.yml include/mien/fap/fap_table_io.hpp \
  share/man/man1/mien-asm-fit.1 share/doc/mien/cli.md; do
  expect_file "$prefix/$f"
done
config=$(find "$prefix" -name mienConfig.cmake | head -n 1)
[ -n "$config" ] && ok || fail "no mienConfig.cmake installed"
pc=$(find "$prefix" -name mien.pc | head -n 1)
[ -n "$pc" ] && ok || fail "no mien.pc installed"

# find_package(mien) from the prefix.
if cmake -S "$src/tests/install/consumer" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$prefix" \
  >"$work/consumer.log" 2>&1 && cmake --build "$work/consumer" >>"$work/consumer.log" 2>&1; then ok; else
  fail "consumer project with find_package(mien)"; cat "$work/consumer.log"; fi
check "consumer runs" 0 "points 68" -- "$work/consumer/consumer"
grep -q "^shipped $prefix/share/mien$" "$work/out.txt" && ok ||
  { fail "the consumer found the shipped files elsewhere"; cat "$work/out.txt"; }
grep -q "^expressions .*happy" "$work/out.txt" && ok || fail "the shipped table has no happy"

# pkg-config from the prefix.
if PKG_CONFIG_PATH=$(dirname "$pc") g++ -std=c++17 "$src/tests/install/consumer/main.cpp" \
  -o "$work/consumer_pc" $(PKG_CONFIG_PATH=$(dirname "$pc") pkg-config --cflags --libs mien) \
  >"$work/pc.log" 2>&1; then ok; else fail "consumer with pkg-config"; cat "$work/pc.log"; fi
check "pkg-config consumer runs" 0 "points 68" -- "$work/consumer_pc"

# The installed tools: version, help without the build tree, man pages.
check "--version" 0 "mien-asm-fit $(sed -n 's/^project(mien VERSION \([0-9.]*\).*/\1/p' "$src/CMakeLists.txt") (git " -- \
  "$prefix/bin/mien-asm-fit" --version
check "mien-eval --version" 0 "mien-eval " -- "$prefix/bin/mien-eval" --version
check "--help names the installed model" 0 "$prefix/share/mien/models/asm_helen68.yml" -- \
  "$prefix/bin/mien-asm-fit" --help
for tool in mien-asm-train mien-asm-fit mien-eval mien-fap-learn mien-stylize mien-portrait; do
  check "man $tool" 0 "$tool" -- env MANWIDTH=100 man -l "$prefix/share/man/man1/$tool.1"
done

# The Python module, where it was built: imported from the prefix, it uses the prefix's models.
module=$(find "$prefix" -name 'mien.cpython-*.so' | head -n 1)
if [ -n "$module" ]; then
  check "python import" 0 "$prefix/share/mien/models" -- env PYTHONPATH="$(dirname "$module")" \
    /usr/bin/python3 -c 'import mien; print(mien.shipped_models(), mien.__version__)'
fi

# Moved: the tools find the models next to them, not at the old prefix.
mv "$prefix" "$work/moved"
check "moved prefix" 0 "$work/moved/share/mien/models/asm_helen68.yml" -- "$work/moved/bin/mien-asm-fit" --help
check "moved tool fits the sample" 0 "" -- "$work/moved/bin/mien-asm-fit" --out "$work/fit" -q \
  "$src/data/samples/astronaut.png"
expect_file "$work/fit/astronaut.pts"
# A BMP goes to OpenCV's codecs through the module installed beside libmien_core (LD_DEBUG names
# what the loader opens: the moved prefix's module, not the build tree's).
/usr/bin/python3 -c 'import sys, zlib, struct
w, h = 4, 2
rows = b"".join(bytes([10, 20, 30] * w) + b"\0" * ((4 - 3 * w % 4) % 4) for _ in range(h))
head = struct.pack("<2sIHHI", b"BM", 54 + len(rows), 0, 0, 54)
info = struct.pack("<IiiHHIIiiII", 40, w, h, 1, 24, 0, len(rows), 2835, 2835, 0, 0)
open(sys.argv[1], "wb").write(head + info + rows)' "$work/small.bmp"
check "installed module reads a BMP" 0 "$work/moved/" -- sh -c \
  "LD_DEBUG=files '$work/moved/bin/mien-stylize' -q '$work/small.bmp' '$work/small.png' 2>&1 |
   grep 'calling init: .*libmien_opencv_codecs'"
expect_file "$work/small.png"
finish
