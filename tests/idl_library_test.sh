#!/usr/bin/env bash
# mqa_idl_library (cmake/MqaIdl.cmake) used the way a new component would: configure and build
# tests/idl_library (its own IDL, including one of mqa's), then run the round-trip program.
set -euo pipefail
src="$(cd "$(dirname "$0")/.." && pwd)"
work="${MQA_TEST_TMP:-$(mktemp -d)}/idl_library"
rm -rf "$work"
cmake -S "$src/tests/idl_library" -B "$work" -G Ninja -DMQA_SOURCE_DIR="$src" >/dev/null
cmake --build "$work" -j 1 >/dev/null
for f in demo/msg/Reading.h demo/msg/ReadingPubSubTypes.cxx std_msgs/msg/Header.h; do
  found=$(find "$work/generated" -path "*/$f" | head -1)
  [ -n "$found" ] || { echo "FAIL: $f was not generated into the build tree"; exit 1; }
done
if find "$src/tests/idl_library" -name '*.cxx' | grep -q .; then
  echo "FAIL: generated code landed in the source tree"; exit 1
fi
"$work/roundtrip"
