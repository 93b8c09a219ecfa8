#!/usr/bin/env bash
# Regression tests of the issue "Reliability": one check per finding that once hung, crashed, lost
# data, stopped a batch or made garbage with exit 0. Each names the finding it guards.
# usage: test_reliability.sh TOOLS_DIR SOURCE_DIR
set -u
tools=$1
src=$2
sample="$src/data/samples/astronaut.png"
source "$(dirname "$0")/lib.sh"
hidden_files() { find "$1" -name '.*' ! -name . | head -5; }
# Runs a tool with its memory bounded to MB megabytes: by the address space (ulimit -v), or, in a
# sanitizer build (whose shadow memory needs terabytes of address space), by ASan's largest
# allocation. Either way an allocation of what a hostile file declares ends the run differently.
with_memory() {  # with_memory MB command...
  local mb=$1
  shift
  if grep -qa __asan_init "$1"; then
    ASAN_OPTIONS="${ASAN_OPTIONS:-}:max_allocation_size_mb=$mb:allocator_may_return_null=0" "$@"
  else
    (ulimit -v $((mb * 1024)) && exec "$@")
  fi
}

"$tools/mien-asm-fit" --out "$work/fit" "$sample" -q >/dev/null 2>&1
base="$work/fit/astronaut.pts"
[ -s "$base" ] && ok || fail "mien-asm-fit gave no landmarks for the sample"
# Writes a .pts like $base with every point mapped by the awk expressions for x and y.
map_pts() {  # map_pts OUT XEXPR YEXPR
  awk "NR<=3 || \$1==\"}\" { print; next } { x = \$1; y = \$2; printf \"%.3f %.3f\\n\", $2, $3 }" \
    "$base" >"$1"
}

# --- Hangs: plot axes so small that the tick loop never ended.
mkdir -p "$work/truth" "$work/pred"
cp "$sample" "$work/truth/a.png" && cp "$base" "$work/truth/a.pts" && cp "$base" "$work/pred/a.pts"
check "eval landmarks with a tiny CED axis ends" 0 "" -- timeout 30 "$tools/mien-eval" landmarks \
  --truth "$work/truth" --pred "$work/pred" --ced-max 1e-20 --out "$work/ev" -q
mkdir -p "$work/set/neutral" "$work/set/smiling"
for s in a b c; do
  cp "$sample" "$work/set/neutral/$s.png" && cp "$sample" "$work/set/smiling/$s.png"
  map_pts "$work/set/neutral/$s.pts" "x" "y"
  map_pts "$work/set/smiling/$s.pts" "x + (NR==52 ? -3 : (NR==58 ? 3 : 0))" "y - (NR==52 || NR==58 ? 3 : 0)"
done
check "eval warp with two almost equal mu ends" 0 "" -- timeout 60 "$tools/mien-eval" warp \
  --set "$work/set" --learn --mu 1,1.0000000000000002 --out "$work/ew" -q

# Valid YAML that OpenCV 4.6's parser still looped on, past the libyaml check (found by fuzzing).
printf '%%YAML:1.0\n---%%YAML:1.0\n-\n--\n' >"$work/hang2.yml"
check "a model with a document marker and a directive ends" 1 "'---' followed by text" -- \
  timeout 20 "$tools/mien-asm-fit" --model "$work/hang2.yml" --out "$work/o_hang2" "$sample"

# --- The dlib XML reader: part indices that overflowed an int or asked for 16 GB.
for index in 2147483647 1000000000; do
  cat >"$work/parts_$index.xml" <<EOF
<dataset><images><image file='a.png'><box top='1' left='1' width='10' height='10'>
<part name='$index' x='3' y='4'/></box></image></images></dataset>
EOF
  cp "$sample" "$work/a.png"
  check "imglab part index $index is refused" 1 "parts_$index.xml" -- with_memory 4000 \
    "$tools/mien-asm-train" --data "$work/parts_$index.xml" --out "$work/m_$index.yml" -q
done

# --- Silent data loss.
mkdir -p "$work/annotated"
cp "$sample" "$work/annotated/x.png" && cp "$base" "$work/annotated/x.pts" && cp "$base" "$work/x.before"
check "fit --match-truth refuses to overwrite the annotation it read" 2 "refusing to overwrite" -- \
  "$tools/mien-asm-fit" --match-truth --out "$work/annotated" "$work/annotated/x.png"
cmp -s "$work/annotated/x.pts" "$work/x.before" && ok || fail "the annotation was changed"
cp "$src/models/schemes/ibug68.yml" "$work/scheme.yml" && cp "$work/scheme.yml" "$work/scheme.before"
check "learn refuses --table1 onto its scheme file" 2 "refusing to overwrite" -- \
  "$tools/mien-fap-learn" --scheme "$work/scheme.yml" --table1 "$work/scheme.yml"
cmp -s "$work/scheme.yml" "$work/scheme.before" && ok || fail "the scheme file was changed"
mkdir -p "$work/s1" "$work/s2"
cp "$sample" "$work/s1/same.png" && cp "$sample" "$work/s2/same.png"
check "portrait refuses two inputs of one stem" 2 "share the stem 'same'" -- \
  "$tools/mien-portrait" --out "$work/same" --pts "$base" --pts "$base" "$work/s1/same.png" "$work/s2/same.png"
# A folder written by two runs holds the second run's files only; a file of the user's is kept.
check "portrait, first run" 0 "" -- "$tools/mien-portrait" --out "$work/twice" --pts "$base" \
  --expressions happy,sad --no-stylize "$sample"
check "portrait, second run" 0 "" -- "$tools/mien-portrait" --out "$work/twice" --pts "$base" \
  --expressions surprised "$sample"
[ ! -e "$work/twice/astronaut/happy.png" ] && [ -s "$work/twice/astronaut/surprised_portrait.png" ] &&
  ok || fail "the folder mixes the files of two runs: $(ls "$work/twice/astronaut" | tr '\n' ' ')"
[ -z "$(hidden_files "$work/twice")" ] && ok || fail "hidden files left: $(hidden_files "$work/twice")"
printf 'notes' >"$work/twice/astronaut/notes.txt"
check "portrait keeps a folder holding a user's file" 2 "holds notes.txt" -- \
  "$tools/mien-portrait" --out "$work/twice" --pts "$base" "$sample"
[ -s "$work/twice/astronaut/notes.txt" ] && ok || fail "the user's file is gone"
# A run ended by SIGTERM leaves no temporary file and no half-written folder.
# The signal is sent once the first face's folder is in place, so it lands mid-batch however fast
# the machine is (a fixed delay let an idle machine finish a short batch before it).
for i in $(seq 1 30); do cp "$sample" "$work/batch_$i.png"; done
"$tools/mien-portrait" --out "$work/killed" --threads 1 -q "$work"/batch_*.png >/dev/null 2>&1 &
batch=$!
for _ in $(seq 1 600); do
  [ -n "$(ls "$work/killed" 2>/dev/null | grep -v '^\.')" ] && break
  sleep 0.05
done
kill -TERM "$batch" 2>/dev/null
wait "$batch"
[ $? = 143 ] && ok || fail "the batch of 30 ended before the signal: the test says nothing"
[ -z "$(hidden_files "$work/killed")" ] && ok || fail "a killed run left: $(hidden_files "$work/killed")"
for d in "$work"/killed/*/; do
  [ -d "$d" ] || continue  # none finished before the signal
  [ -s "$d/report.json" ] && [ -s "$d/sheet.png" ] || fail "a killed run left a partial folder $d"
done

# --- A batch that stops: a 1x1 photo and coincident points end only their own input.
python3 - "$work/tiny.png" <<'PY'
import sys, zlib, struct
def chunk(t, d): return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d) & 0xffffffff)
open(sys.argv[1], 'wb').write(b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', 1, 1, 8, 2, 0, 0, 0)) + chunk(b'IDAT', zlib.compress(b'\x00\x80\x80\x80')) + chunk(b'IEND', b''))
PY
map_pts "$work/coincident.pts" "200" "200"
cp "$sample" "$work/ok.png"
check "portrait batch goes on past a 1x1 photo" 3 "$work/tiny.png: " -- \
  "$tools/mien-portrait" --out "$work/b1" --pts "$base" --pts "$base" "$work/tiny.png" "$work/ok.png"
[ -s "$work/b1/ok/sheet.png" ] && ok || fail "the batch stopped at the 1x1 photo"
check "portrait batch goes on past coincident points" 3 "$work/astronaut.png: " -- bash -c \
  "cp \"$sample\" \"$work/astronaut.png\"; exec \"$tools/mien-portrait\" --out \"$work/b2\" \
   --pts \"$work/coincident.pts\" --pts \"$base\" \"$work/astronaut.png\" \"$work/ok.png\""
[ -s "$work/b2/ok/sheet.png" ] && [ ! -e "$work/b2/astronaut" ] && ok ||
  fail "coincident points: the batch stopped or left files"

# --- Values that passed validation and made garbage.
check "stylize --c2 inf" 2 "c2 out of range: inf" -- "$tools/mien-stylize" "$sample" "$work/c2.png" --c2 inf
check "stylize --sigma 1e-300" 2 "sigma out of range" -- "$tools/mien-stylize" "$sample" "$work/sg.png" --sigma 1e-300
[ ! -e "$work/c2.png" ] && [ ! -e "$work/sg.png" ] && ok || fail "a refused filter wrote a portrait"
mkdir -p "$work/train"
cp "$sample" "$work/train/a.png" && cp "$base" "$work/train/a.pts"
check "train --regularisation inf" 2 "regularisation out of range: inf" -- \
  "$tools/mien-asm-train" --data "$work/train" --regularisation inf --out "$work/reg.yml" -q
map_pts "$work/far.pts" "x + 1e12" "y"
check "portrait of a .pts point at 1e12" 3 "landmarks" -- \
  "$tools/mien-portrait" --out "$work/far" --pts "$work/far.pts" "$sample"
cp -r "$work/set" "$work/absurd" && cp "$work/far.pts" "$work/absurd/neutral/b.pts"
check "learn names an absurd .pts" 3 "$work/absurd/neutral/b.pts" -- \
  "$tools/mien-fap-learn" --set "$work/absurd" --out "$work/absurd.yml" --no-textures

# --- Resources: a 1 KB PNG that declares 20000 x 20000 pixels is refused from its header, with
# memory to spare (within 1 GB, decoding it would fail differently).
python3 - "$work/huge.png" <<'PY'
import sys, zlib, struct
def chunk(t, d): return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d) & 0xffffffff)
w = h = 20000
open(sys.argv[1], 'wb').write(b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', w, h, 8, 2, 0, 0, 0)) + chunk(b'IDAT', zlib.compress((b'\x00' + b'\x80' * 3 * w) * 8)) + chunk(b'IEND', b''))
PY
check "stylize refuses 20000x20000 pixels from the header" 1 "20000x20000 pixels is more than the cap" -- \
  with_memory 1000 "$tools/mien-stylize" "$work/huge.png" "$work/huge_out.png"
check "--max-pixels lowers the cap" 1 "512x512 pixels is more than the cap of 1000" -- \
  "$tools/mien-stylize" --max-pixels 1000 "$sample" "$work/cap.png"
check "a bad MIEN_MAX_PIXELS is refused at once" 2 "MIEN_MAX_PIXELS=lots" -- \
  env MIEN_MAX_PIXELS=lots "$tools/mien-stylize" "$sample" "$work/cap.png"
# A model that declares a 100000 x 100000 matrix is refused before it is allocated.
sed '0,/rows: [0-9]*/s//rows: 100000/; 0,/cols: [0-9]*/s//cols: 100000/' "$src/models/asm_helen68.yml" \
  >"$work/bigmatrix.yml"
check "a model declaring a 40 GB matrix" 1 "$work/bigmatrix.yml" -- with_memory 4000 \
  "$tools/mien-asm-fit" --model "$work/bigmatrix.yml" --out "$work/o1" "$sample"
grep -q "OpenCV(" "$work/err.txt" && fail "a raw OpenCV text escaped: $(head -1 "$work/err.txt")" || ok

# --- Smaller: libpng's own lines beside the tool's.
head -c 2000 "$sample" >"$work/cut.png"
check "a cut PNG is named by the tool alone" 1 "$work/cut.png: corrupt PNG" -- \
  "$tools/mien-stylize" "$work/cut.png" "$work/cut_out.png"
grep -q "libpng" "$work/err.txt" && fail "libpng spoke: $(grep libpng "$work/err.txt")" || ok

finish
