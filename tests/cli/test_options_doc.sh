#!/usr/bin/env bash
# docs/options.md is what scripts/options_doc.sh makes from the tools' --help: the reference
# cannot drift from the code.
# usage: test_options_doc.sh TOOLS_DIR SOURCE_DIR
set -u
tools=$1
src=$2
source "$src/tests/cli/lib.sh"
"$src/scripts/options_doc.sh" "$tools" >"$work/options.md" && ok || fail "options_doc.sh failed"
if diff -u "$src/docs/options.md" "$work/options.md" >"$work/diff.txt"; then ok; else
  fail "docs/options.md is out of date: run scripts/options_doc.sh > docs/options.md"
  head -40 "$work/diff.txt"
fi
grep -q -- '--style arg (=portrait)' "$work/options.md" && ok || fail "defaults are not printed as written"
finish
