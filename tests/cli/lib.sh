# Sourced by the CLI test scripts: a scratch folder, pass/fail counters and the checks.
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
passes=0

ok() { passes=$((passes + 1)); }
fail() { echo "FAIL $1"; failures=$((failures + 1)); }

check() {  # check NAME EXPECTED_CODE NEEDLE -- command...
  local name=$1 want=$2 needle=$3
  shift 4
  "$@" >"$work/out.txt" 2>"$work/err.txt"
  local got=$?
  if [ "$got" != "$want" ]; then
    fail "$name: exit $got, expected $want"; cat "$work/err.txt"; return
  fi
  if [ -n "$needle" ] && ! grep -qF -- "$needle" "$work/out.txt" "$work/err.txt"; then
    fail "$name: output lacks '$needle'"; cat "$work/out.txt" "$work/err.txt"; return
  fi
  ok
}

expect_file() {  # a non-empty output
  if [ -s "$1" ]; then ok; else fail "missing output $1"; fi
}

finish() {  # the summary line and the exit code
  echo "$passes passed, $failures failed"
  [ "$failures" = 0 ]
}
