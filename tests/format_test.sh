#!/usr/bin/env bash
# Every C++ source of ours is clang-formatted (.clang-format, Google base).
set -euo pipefail
cd "${MQA_SOURCE_DIR:?}"
mapfile -t files < <(git ls-files '*.h' '*.cc' '*.cpp' 2>/dev/null || find components simulation tests -name '*.h' -o -name '*.cc')
bad=()
for f in "${files[@]}"; do
  [ -f "$f" ] || continue
  clang-format --dry-run -Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done
if [ ${#bad[@]} -gt 0 ]; then
  printf 'not clang-formatted (run clang-format -i):\n'; printf '  %s\n' "${bad[@]}"
  exit 1
fi
echo "format_test: ${#files[@]} files formatted"
