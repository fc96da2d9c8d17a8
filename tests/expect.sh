# Shared by the shell tests (source it): counters and two checks.
#   expect NAME CODE PATTERN -- COMMAND...  exit code CODE and PATTERN in its output
#   check NAME COMMAND...                   the command succeeds
passed=0 failed=0

expect() {
  local name=$1 code=$2 pattern=$3
  shift 4
  local out rc
  out=$("$@" 2>&1)
  rc=$?
  if [ "$rc" -eq "$code" ] && grep -q -- "$pattern" <<<"$out"; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
    echo "FAIL $name: exit $rc (want $code), output:"
    echo "$out" | tail -20
  fi
}

check() {
  local name=$1
  shift
  if "$@"; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL $name"; fi
}
