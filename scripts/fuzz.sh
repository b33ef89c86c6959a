#!/usr/bin/env bash
# Fuzzes the world and configuration loaders with libFuzzer (clang, with AddressSanitizer and
# UndefinedBehaviorSanitizer) for a given time, from a corpus of the shipped worlds and the
# default configuration. A crash leaves its input as build-fuzz/crash-*; add it to
# tests/data/fuzz/ (world_*.yaml or config_*.yaml, without the leading selector byte).
#
#   bash scripts/fuzz.sh [SECONDS]        (default 60)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
command -v clang++ > /dev/null || { echo "fuzz.sh: needs clang++ (Debian: apt install clang)" >&2; exit 2; }
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ -DQUADSIM_FUZZ=ON > /dev/null
cmake --build build-fuzz --target loader_fuzzer -j2 > /dev/null
# the corpus: each shipped world behind the selector byte 0, the default configuration behind 1
corpus=build-fuzz/corpus
mkdir -p "$corpus"
for w in worlds/*.yaml; do
  { printf '\0'; cat "$w"; } > "$corpus/world_$(basename "$w")"
done
{ printf '\1'; build/bin/quadsim config --yaml 2> /dev/null || true; } > "$corpus/config_default.yaml"
cd build-fuzz
# leak checks off: libOSMesa and MuJoCo keep allocations until exit (not ours)
ASAN_OPTIONS=detect_leaks=0 ./bin/loader_fuzzer -max_total_time="$seconds" -max_len=65536 \
  -timeout=10 -print_final_stats=1 corpus
