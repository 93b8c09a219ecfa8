#!/usr/bin/env bash
# End-to-end checks of mien-fap-learn, mien-eval warp, mien-stylize and mien-portrait on good and
# bad input: exit codes, one-line messages naming the file or stage, every output present with the
# right size, nothing written when a run fails, inputs untouched.
# usage: test_fap_portrait_tools.sh TOOLS_DIR SOURCE_DIR
set -u
tools=$1
src=$2
sample="$src/data/samples/astronaut.png"
source "$(dirname "$0")/lib.sh"
png_size() {  # prints WIDTHxHEIGHT of a PNG from its IHDR chunk
  od -An -tu1 -j16 -N8 "$1" | awk '{ printf "%dx%d", $1*16777216+$2*65536+$3*256+$4, $5*16777216+$6*65536+$7*256+$8 }'
}
expect_png() {  # expect_png FILE SIZE
  if [ -s "$1" ] && [ "$(png_size "$1")" = "$2" ]; then ok; else fail "$1: expected a ${2} PNG, got '$( [ -s "$1" ] && png_size "$1")'"; fi
}

for t in mien-fap-learn mien-stylize mien-portrait; do
  check "$t --help" 0 "usage" -- "$tools/$t" --help
done
check "eval warp --help" 0 "usage" -- "$tools/mien-eval" warp --help

# A small expression set in the one-folder-per-expression layout: the sample's fitted landmarks,
# three "subjects" (slightly shifted copies), smiling = mouth corners out and up by a few pixels.
"$tools/mien-asm-fit" --out "$work/fit" "$sample" -q >/dev/null 2>&1
base="$work/fit/astronaut.pts"
[ -s "$base" ] && ok || fail "mien-asm-fit gave no landmarks for the sample"
make_pts() {  # make_pts OUT DX SMILE
  awk -v dx="$2" -v smile="$3" 'NR<=3 || $1=="}" { print; next }
    { i = NR - 4; x = $1 + dx; y = $2;
      if (i == 48) { x -= smile; y -= smile } if (i == 54) { x += smile; y -= smile }
      printf "%.3f %.3f\n", x, y }' "$base" >"$1"
}
for s in a b c; do
  dx=$([ $s = a ] && echo 0 || ([ $s = b ] && echo 1 || echo -1))
  mkdir -p "$work/set/neutral" "$work/set/smiling"
  cp "$sample" "$work/set/neutral/$s.png"
  cp "$sample" "$work/set/smiling/$s.png"
  make_pts "$work/set/neutral/$s.pts" "$dx" 0
  make_pts "$work/set/smiling/$s.pts" "$dx" 4
done

check "learn without --set" 2 "--set is required" -- "$tools/mien-fap-learn" --out "$work/t.yml"
first=$(ls "$work/set/neutral/"*.png | head -1)
cp "$first" "$work/image.before"
check "learn refuses a report onto a set's image" 2 "refusing to overwrite" -- "$tools/mien-fap-learn" \
  --set "$work/set" --out "$work/t0.yml" --report "$first"
cmp -s "$first" "$work/image.before" && ok || fail "the set's image was changed"
check "learn refuses groups onto an annotation" 2 "refusing to overwrite" -- "$tools/mien-fap-learn" \
  --set "$work/set" --out "$work/t0.yml" --groups "${first%.png}.pts"
[ ! -e "$work/t0.yml" ] && ok || fail "a refused run still wrote the table"
check "learn bad rule" 2 "learning rule: unknown value 'median'" -- "$tools/mien-fap-learn" --set "$work/set" --rule median --out "$work/t.yml"
check "learn refuses lids of an expression the set lacks" 2 "no usable photo shows 'wink' (the sets show: happy)" -- \
  "$tools/mien-fap-learn" --set "$work/set" --refine-lids wink --out "$work/t_lids.yml"
[ ! -e "$work/t_lids.yml" ] && ok || fail "a refused --refine-lids run still wrote the table"
check "learn with the smiles' lids from the photos" 0 "lids from the photos, happy, left_eye: 3 photos" -- \
  "$tools/mien-fap-learn" --set "$work/set" --refine-lids smiling --out "$work/t_lids.yml" \
  --report "$work/t_lids.json"
grep -q '"upper_closed"' "$work/t_lids.json" && ok || fail "the report has no lid fits"
check "learn the small set" 0 "Table 1" -- "$tools/mien-fap-learn" --set "$work/set" --out "$work/t.yml" --sources
grep -q "happy  *3" "$work/out.txt" && ok || fail "learn: happy should have 3 subjects"
grep -q "happy: .* over 3 subjects" "$work/out.txt" && ok || fail "learn: no agreement of the subjects' moves"
grep -qF "smiling/a.png" "$work/out.txt" && ok || fail "learn --sources lists the images"
[ -s "$work/t.yml" ] && ok || fail "learn wrote no table"

# The landmarks a table was learned from, saved with a manifest that --set reads back, and drawn.
check "learn, saving the landmarks and their overlays" 0 "wrote 6 overlays" -- "$tools/mien-fap-learn" \
  --set "$work/set" --out "$work/t_saved.yml" --save-landmarks "$work/saved" --overlay "$work/overlays" \
  --groups "$work/g_saved.csv" --report "$work/learn_report.json"
[ "$(ls "$work/saved/"*.pts | wc -l)" = 6 ] && [ "$(ls "$work/overlays/"*.jpg | wc -l)" = 6 ] && ok ||
  fail "--save-landmarks/--overlay: not one file per image"
[ -s "$work/saved/a_happy_a.pts" ] && ok || fail "--save-landmarks: no <subject>_<expression>_<stem>.pts"
check "learn again from the saved manifest" 0 "happy" -- "$tools/mien-fap-learn" --set "$work/saved/landmarks.csv" \
  --out "$work/t_again.yml" --groups "$work/g_again.csv"
cmp -s "$work/g_saved.csv" "$work/g_again.csv" && ok || fail "the saved landmarks teach another table"
grep -q '"run"' "$work/learn_report.json" && grep -q '"images"' "$work/learn_report.json" && ok ||
  fail "learn --report: no run header or images"
cp "$work/saved/landmarks.csv" "$work/manifest.before"
check "learn refuses to save landmarks over the ones it reads" 2 "refusing to overwrite" -- \
  "$tools/mien-fap-learn" --set "$work/saved/landmarks.csv" --out "$work/t_x.yml" --save-landmarks "$work/saved"
cmp -s "$work/saved/landmarks.csv" "$work/manifest.before" && ok || fail "the manifest read was changed"

mkdir -p "$work/noneutral/smiling" && cp "$work/set/smiling/"* "$work/noneutral/smiling/"
check "set without neutral" 2 "no neutral faces" -- "$tools/mien-fap-learn" --set "$work/noneutral" --out "$work/t2.yml"
[ ! -e "$work/t2.yml" ] && ok || fail "a failed learn left $work/t2.yml"
mkdir -p "$work/one/neutral" "$work/one/smiling"
cp "$work/set/neutral/a."* "$work/one/neutral/" && cp "$work/set/smiling/a."* "$work/one/smiling/"
check "expression with one subject" 2 "'happy' has 1 usable subject" -- "$tools/mien-fap-learn" --set "$work/one" --out "$work/t3.yml"
[ ! -e "$work/t3.yml" ] && ok || fail "a failed learn left $work/t3.yml"
cp -r "$work/set" "$work/broken" && printf 'not an image' >"$work/broken/neutral/d.png"
check "unreadable image is skipped (exit 3)" 3 "skipped $work/broken/neutral/d.png: $work/broken/neutral/d.png: not a readable image" -- \
  "$tools/mien-fap-learn" --set "$work/broken" --out "$work/t4.yml"
check "learn refuses to overwrite an input" 2 "refusing to overwrite" -- "$tools/mien-fap-learn" --set "$work/set" --out "$work/set/neutral/a.pts"
check "missing set" 1 "$work/nothing: cannot open expression set" -- "$tools/mien-fap-learn" --set "$work/nothing" --out "$work/t5.yml"

check "eval warp needs --fap or --learn" 2 "exactly one of --fap and --learn" -- "$tools/mien-eval" warp --set "$work/set" --out "$work/ew"
check "eval warp --learn" 0 "happy" -- "$tools/mien-eval" warp --set "$work/set" --learn --mu 1,2 --out "$work/ew" -q
for f in report.json cases.csv summary.csv sheet.png; do [ -s "$work/ew/$f" ] && ok || fail "eval warp: no $f"; done
grep -q '"agreement"' "$work/ew/report.json" && ok || fail "eval warp --learn: no agreement in report.json"
head -1 "$work/g_saved.csv" | grep -q ',agreement,agreement_subjects$' && ok || fail "--groups: no agreement columns"
[ "$(grep -c '^happy,' "$work/ew/summary.csv")" = 2 ] && ok || fail "eval warp: summary should have a row per mu"
check "eval warp --refine-lids without --learn" 2 "it needs --learn" -- "$tools/mien-eval" warp \
  --set "$work/set" --fap "$work/t.yml" --refine-lids smiling --out "$work/ew3"
check "eval warp --learn with lids from the photos, plain mesh" 0 "lids re-placed from the photos on 3 faces" -- \
  "$tools/mien-eval" warp --set "$work/set" --learn --refine-lids smiling --plain-mesh --out "$work/ew4"
grep -q "left_eye_mad_ratio" "$work/ew4/summary.csv" && ok || fail "eval warp: no per-eye figures"
check "eval warp bad mu" 2 "'x' is not a number" -- "$tools/mien-eval" warp --set "$work/set" --learn --mu 1,x --out "$work/ew2"

# mien-stylize
check "stylize the sample" 0 "dct solver" -- "$tools/mien-stylize" "$sample" "$work/s.png"
expect_png "$work/s.png" 512x512
check "stylize with pcg" 0 "pcg solver" -- "$tools/mien-stylize" "$sample" "$work/s2.png" --solver pcg --colour per-channel
check "stylize bad c2" 2 "c2 out of range: 0.5" -- "$tools/mien-stylize" "$sample" "$work/s3.png" --c2 0.5
check "stylize missing input" 1 "$work/missing.png" -- "$tools/mien-stylize" "$work/missing.png" "$work/s4.png"
[ ! -e "$work/s4.png" ] && ok || fail "stylize wrote an output for a missing input"
cp "$sample" "$work/in.png"
check "stylize refuses to overwrite its input" 2 "refusing to overwrite" -- "$tools/mien-stylize" "$work/in.png" "$work/in.png"
cmp -s "$sample" "$work/in.png" && ok || fail "stylize changed its input"

# mien-eval portrait: the filter measured inside the sample's fitted landmarks, run by the tool
# and, with --measure, on mien-stylize's output of the same photo: the same figures.
mkdir -p "$work/pe" "$work/pe_made" "$work/pe_bad"
cp "$sample" "$work/pe/astronaut.png"
cp "$base" "$work/pe/astronaut.pts"
check "eval portrait" 0 "faces: 1" -- "$tools/mien-eval" portrait --data "$work/pe" --out "$work/pe_out"
for f in per_image.csv summary.csv report.json; do expect_file "$work/pe_out/$f"; done
awk -F, 'NR == 2 && $3 >= 0 && $3 <= 3 && $4 < 1 && $5 >= 1 { found = 1 } END { exit !found }' \
  "$work/pe_out/per_image.csv" && ok || fail "eval portrait: tone, texture or contrast off: $(cat "$work/pe_out/per_image.csv")"
cp "$work/s.png" "$work/pe_made/astronaut.png"
check "eval portrait --measure" 0 "faces: 1" -- "$tools/mien-eval" portrait --data "$work/pe" --measure "$work/pe_made" --out "$work/pe_out2"
cmp -s "$work/pe_out/per_image.csv" "$work/pe_out2/per_image.csv" && ok || fail "eval portrait: --measure of mien-stylize's output differs from the tool's own run"
"$tools/mien-stylize" -q "$src/data/samples/london_010_neutral.jpg" "$work/pe_bad/astronaut.png"
check "eval portrait --measure of another size" 1 "not of the photo's size" -- "$tools/mien-eval" portrait --data "$work/pe" --measure "$work/pe_bad"
check "eval portrait --measure with filter options" 2 "--measure" -- "$tools/mien-eval" portrait --data "$work/pe" --measure "$work/pe_made" --c2 3
check "eval portrait without --data" 2 "--data" -- "$tools/mien-eval" portrait
mkdir -p "$work/pe2" && cp "$work/pe/astronaut.png" "$work/pe/astronaut.pts" "$work/pe2/"
check "eval portrait of two sets with the same names" 0 "faces: 2" -- "$tools/mien-eval" portrait --data "$work/pe/" --data "$work/pe2" --out "$work/pe_out3"
grep -q '^pe_astronaut,' "$work/pe_out3/per_image.csv" && grep -q '^pe2_astronaut,' "$work/pe_out3/per_image.csv" && ok ||
  fail "eval portrait: faces of two sets not named by their set: $(cut -d, -f1 "$work/pe_out3/per_image.csv" | tr '\n' ' ')"
cp "$work/pe/astronaut.png" "$work/pe_in.png"
check "eval portrait refuses to write portraits over its photos" 2 "refusing to overwrite" -- "$tools/mien-eval" portrait --data "$work/pe" --portraits "$work/pe"
cmp -s "$work/pe/astronaut.png" "$work/pe_in.png" && ok || fail "eval portrait overwrote its input"
check "eval portrait of one set twice" 2 "two faces are named" -- "$tools/mien-eval" portrait --data "$work/pe" --data "$work/pe"
cp "$sample" "$work/pe/unlabelled.png"
check "eval portrait: an image without landmarks" 3 "unlabelled.png: no landmarks" -- "$tools/mien-eval" portrait --data "$work/pe"

# mien-portrait: the main job on the sample.
check "portrait of the sample" 0 "3 expressions and portraits" -- "$tools/mien-portrait" --out "$work/p" "$sample"
check "portrait with overlays" 0 "" -- "$tools/mien-portrait" -q --no-stylize --expressions happy --overlay \
  --out "$work/p_overlay" "$sample"
for f in neutral_landmarks.png happy_landmarks.png; do expect_png "$work/p_overlay/astronaut/$f" 512x512; done
grep -q '"effective_mu"' "$work/p_overlay/astronaut/report.json" && grep -q '"commit"' "$work/p_overlay/astronaut/report.json" &&
  ok || fail "portrait report.json lacks effective_mu or the run header"
grep -q "libpng\|warning" "$work/err.txt" && fail "a library spoke on stderr: $(head -1 "$work/err.txt")" || ok
neutral="$src/data/samples/london_010_neutral.jpg"
check "portrait of the neutral demo face, with its figure" 0 "3 expressions and portraits" -- \
  "$tools/mien-portrait" --out "$work/pn" --figure "$work/figure.jpg" --figure-width 480 "$neutral"
grep -q "libpng\|warning" "$work/err.txt" && fail "a library spoke on stderr: $(head -1 "$work/err.txt")" || ok
[ "$(od -An -tx1 -N3 "$work/figure.jpg" | tr -d ' ')" = ffd8ff ] && ok || fail "--figure .jpg is not a JPEG"
awk 'NR<=3{print;next} /^}/{print;next} {printf "%.3f %.3f\n", $1+5000, $2+5000}' \
  "$work/pn/london_010_neutral/neutral.pts" >"$work/off.pts"
check "portrait batch goes on past landmarks off the photo" 3 "landmarks: the landmarks lie outside the photo" -- \
  "$tools/mien-portrait" --out "$work/pb" --pts "$work/off.pts" --pts "$work/pn/london_010_neutral/neutral.pts" \
  "$sample" "$neutral"
[ ! -e "$work/pb/astronaut" ] && ok || fail "the failed input left files behind"
[ -s "$work/pb/london_010_neutral/sheet.png" ] && ok || fail "the batch stopped at the failed input"
check "portrait --figure with two inputs" 2 "--figure: give exactly one input" -- \
  "$tools/mien-portrait" --out "$work/pn2" --figure "$work/f2.jpg" "$neutral" "$sample"
check "portrait --figure of an unknown format" 2 "cannot write images as '.gif'" -- \
  "$tools/mien-portrait" --out "$work/pn3" --figure "$work/f3.gif" "$neutral"
for e in neutral happy sad surprised; do
  expect_png "$work/p/astronaut/$e.png" 512x512
  expect_png "$work/p/astronaut/${e}_portrait.png" 512x512
  [ "$(grep -c '^[0-9]' "$work/p/astronaut/$e.pts")" = 68 ] && ok || fail "$e.pts should hold 68 points"
done
[ -s "$work/p/astronaut/sheet.png" ] && ok || fail "no sheet.png"
grep -q '"held_back_points"' "$work/p/astronaut/report.json" && ok || fail "no report.json with the fold limit"
sheet=$(png_size "$work/p/astronaut/sheet.png")
[ "${sheet#*x}" = 694 ] && ok || fail "sheet.png should be two rows of 320 px tiles (694 high), is $sheet"
check "portrait --no-stylize" 0 "" -- "$tools/mien-portrait" --out "$work/p2" --no-stylize --expressions happy "$sample"
[ -s "$work/p2/astronaut/happy.png" ] && [ ! -e "$work/p2/astronaut/happy_portrait.png" ] && ok || fail "--no-stylize outputs"
check "portrait with given landmarks" 0 "landmarks from" -- "$tools/mien-portrait" --out "$work/p3" --pts "$base" --expressions sad "$sample"
check "portrait unknown expression" 2 "expression 'angry' is not in the FAP table" -- "$tools/mien-portrait" --out "$work/p4" --expressions happy,angry "$sample"
[ ! -e "$work/p4/astronaut" ] && ok || fail "an unknown expression still wrote outputs"
check "portrait contradictory mu" 2 "--mu or --mu-x/--mu-y" -- "$tools/mien-portrait" --out "$work/p4" --mu 2 --mu-x 1 --mu-y 1 "$sample"
check "portrait mu-x alone" 2 "go together" -- "$tools/mien-portrait" --out "$work/p4" --mu-x 1.5 "$sample"
check "portrait mu out of range" 2 "out of range" -- "$tools/mien-portrait" --out "$work/p4" --mu 9 "$sample"
check "portrait --no-stylize with filter options" 2 "contradicts" -- "$tools/mien-portrait" --out "$work/p4" --no-stylize --c2 3 "$sample"
check "portrait --pts count" 2 "one per input" -- "$tools/mien-portrait" --out "$work/p4" --pts "$base" "$sample" "$sample"
python3 - "$work/blank.png" <<'PY' 2>/dev/null || cp "$sample" "$work/blank.png"
import sys, zlib, struct
w = h = 64
raw = b''.join(b'\x00' + b'\x80' * w for _ in range(h))
def chunk(t, d): return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d) & 0xffffffff)
open(sys.argv[1], 'wb').write(b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', w, h, 8, 0, 0, 0, 0)) + chunk(b'IDAT', zlib.compress(raw)) + chunk(b'IEND', b''))
PY
printf 'not an image' >"$work/text.png"
check "portrait batch with bad inputs" 3 "$work/blank.png: landmarks: no face found" -- \
  "$tools/mien-portrait" --out "$work/p5" --expressions happy "$work/blank.png" "$work/text.png" "$sample"
grep -qF "$work/text.png: read: $work/text.png: not a readable image" "$work/err.txt" && ok || fail "unreadable input not reported by stage"
[ -s "$work/p5/astronaut/happy_portrait.png" ] && ok || fail "the batch did not go on after bad inputs"
sed -e 's/^scheme: ibug68/scheme: other68/' -e 's/^   name: ibug68/   name: other68/' "$src/models/fap_default.yml" >"$work/other.yml"
check "table of another scheme" 2 "the table's scheme is other68" -- "$tools/mien-portrait" --out "$work/p6" --fap "$work/other.yml" "$sample"
head -c 3000 "$src/models/fap_default.yml" >"$work/cut.yml"
check "truncated table" 1 "$work/cut.yml" -- "$tools/mien-portrait" --out "$work/p6" --fap "$work/cut.yml" "$sample"
mkdir -p "$work/q/neutral" && cp "$sample" "$work/q/neutral/neutral.png"
check "portrait refuses to overwrite its input" 2 "refusing to overwrite" -- \
  "$tools/mien-portrait" --out "$work/q" --expressions happy "$work/q/neutral/neutral.png"
cmp -s "$sample" "$work/q/neutral/neutral.png" && ok || fail "portrait overwrote its input"

finish
