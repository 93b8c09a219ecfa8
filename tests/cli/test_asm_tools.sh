#!/usr/bin/env bash
# End-to-end checks of mien-asm-train, mien-asm-fit and mien-eval on good and bad input: exit codes,
# one-line messages naming the file, outputs present and inputs untouched.
# usage: test_asm_tools.sh TOOLS_DIR SOURCE_DIR
set -u
tools=$1
src=$2
model="$src/models/asm_helen68.yml"
sample="$src/data/samples/astronaut.png"
source "$(dirname "$0")/lib.sh"

for t in mien-asm-train mien-asm-fit mien-eval; do
  check "$t --help" 0 "usage" -- "$tools/$t" --help
done
check "train without --out" 2 "--out is required" -- "$tools/mien-asm-train" --data "$work"
check "fit unknown option" 2 "unrecognised option" -- "$tools/mien-asm-fit" --out "$work/o" --bogus "$sample"
check "fit bad method" 2 "unknown value 'sideways'" -- "$tools/mien-asm-fit" --out "$work/o" --method sideways "$sample"
check "eval unknown command" 2 "unknown command" -- "$tools/mien-eval" frobnicate
check "fit bad --start-scales" 2 "--start-scales: 'abc' is not a number" -- "$tools/mien-asm-fit" --out "$work/o" --start-scales abc "$sample"
check "fit --start-scales out of range" 2 "start_scales out of range: 9 (0.25..4)" -- "$tools/mien-asm-fit" --out "$work/o" --start-scales 0.8,9 "$sample"
check "fit --start-scales-above negative" 2 "start_scales_above out of range: -1 (0..1e6)" -- "$tools/mien-asm-fit" --out "$work/o" --start-scales 0.8 --start-scales-above -1 "$sample"
check "fit --second-opinion-above negative" 2 "--second-opinion-above must be in 0..1e6" -- "$tools/mien-asm-fit" --out "$work/o" --second-opinion-above -1 "$sample"
check "train --cascade-grid out of range" 2 "grid out of range: 9 (1..6)" -- "$tools/mien-asm-train" --data "$work" --cascade-stages 2 --cascade-grid 9 --out "$work/g.yml"
check "train more local stages than stages" 2 "local_stages out of range: 3 (0..stages)" -- "$tools/mien-asm-train" --data "$work" --cascade-stages 2 --cascade-local-stages 3 --out "$work/l.yml"
check "train --cascade-local-reach out of range" 2 "local_reach out of range: 9 (0..8)" -- "$tools/mien-asm-train" --data "$work" --cascade-stages 2 --cascade-local-stages 1 --cascade-local-reach 9 --out "$work/r.yml"

# Good input: the sample face is found and fitted.
check "fit sample" 0 "fitted 1 of 1" -- "$tools/mien-asm-fit" --model "$model" --out "$work/fit" --overlay "$sample"
check "fit sample, three start scales, mirrored too" 0 "fitted 1 of 1" -- "$tools/mien-asm-fit" --model "$model" --out "$work/fit_scales" --start-scales 0.8,1.25 --mirror-average "$sample"
check "fit sample, second opinions and start sizes above a cost" 0 "fitted 1 of 1" -- "$tools/mien-asm-fit" --model "$model" --out "$work/fit_opinion" --report "$work/fit_opinion.json" --second-opinion-above 0.01 --start-scales 0.8,1.25 --start-scales-above 0.01 "$sample"
grep -q '"second_opinion": true' "$work/fit_opinion.json" || fail "the report does not say the second opinion was asked"
grep -q '"profile_cost"' "$work/fit_opinion.json" || fail "the report gives no profile cost"
expect_file "$work/fit_scales/astronaut.pts"
expect_file "$work/fit/astronaut.pts"
expect_file "$work/fit/astronaut_overlay.png"
[ "$(grep -c '^[0-9.-]* [0-9.-]*$' "$work/fit/astronaut.pts")" = 68 ] && passes=$((passes + 1)) ||
  { echo "FAIL astronaut.pts does not hold 68 points"; failures=$((failures + 1)); }

# Faces from a user's boxes and every detected face.
read -r bx by bw bh <<<"$(awk '/^[0-9.-]+ [0-9.-]+$/ {x=$1-1; y=$2-1; if (n++ == 0) {x0=x1=x; y0=y1=y}
  if (x<x0) x0=x; if (x>x1) x1=x; if (y<y0) y0=y; if (y>y1) y1=y} END {print x0, y0, x1-x0, y1-y0}' \
  "$work/fit/astronaut.pts")"
# A box file's relative paths are taken from its own folder: the sample's path is made absolute.
abs_sample=$(realpath "$sample")
printf '# from the fit\n%s %s %s %s %s\n' "$abs_sample" "$bx" "$by" "$bw" "$bh" > "$work/boxes.txt"
check "fit from --boxes" 0 "fitted 1 of 1" -- "$tools/mien-asm-fit" --model "$model" --out "$work/fromboxes" --boxes "$work/boxes.txt" "$sample"
# Started from the tight box of its own fit, the fit lands within 3 px (mean) of it.
paste "$work/fit/astronaut.pts" "$work/fromboxes/astronaut.pts" | awk 'NF == 4 && $1 ~ /^[0-9.]+$/ {
  d += sqrt(($1-$3)^2 + ($2-$4)^2); n++} END {exit !(n == 68 && d / n < 3)}' && ok ||
  fail "the fit from its own box moved more than 3 px"
printf '%s %s %s %s %s 10\n' "$abs_sample" "$((${bx%.*} + 5))" "${by%.*}" "${bw%.*}" "${bh%.*}" >> "$work/boxes.txt"
check "two --boxes of one image" 0 "(2 faces)" -- "$tools/mien-asm-fit" --model "$model" --out "$work/twoboxes" --boxes "$work/boxes.txt" "$sample"
expect_file "$work/twoboxes/astronaut_0.pts"
expect_file "$work/twoboxes/astronaut_1.pts"
check "an image --boxes does not name" 3 "--boxes gives no box for this image" -- "$tools/mien-asm-fit" --model "$model" --out "$work/nobox" --boxes "$work/boxes.txt" "$src/data/samples/london_010_neutral.jpg"
printf '%s 1 2 0 4\n' "$abs_sample" > "$work/badboxes.txt"
check "a malformed box file" 1 "$work/badboxes.txt:1: the box's width and height must be > 0" -- "$tools/mien-asm-fit" --model "$model" --out "$work/o" --boxes "$work/badboxes.txt" "$sample"
check "--boxes with --match-truth" 2 "give one of" -- "$tools/mien-asm-fit" --model "$model" --out "$work/o" --boxes "$work/boxes.txt" --match-truth "$sample"
check "a bad --box-convention" 2 "--box-convention must be points or detector" -- "$tools/mien-asm-fit" --model "$model" --out "$work/o" --boxes "$work/boxes.txt" --box-convention corners "$sample"
check "--all-faces" 0 "fitted 1 of 1" -- "$tools/mien-asm-fit" --model "$model" --out "$work/all" --all-faces --report "$work/all.json" "$sample"
expect_file "$work/all/astronaut_0.pts"
# The detector's boxes on her suit fit like no face: dropped, and counted in the report.
[ ! -e "$work/all/astronaut_1.pts" ] && grep -q '"rejected": 2' "$work/all.json" && ok ||
  fail "--all-faces kept a box on the astronaut's suit, or did not report the boxes dropped"
check "--all-faces --reject-above 0" 0 "(3 faces)" -- "$tools/mien-asm-fit" --model "$model" --out "$work/allkept" --all-faces --reject-above 0 "$sample"
check "a negative --reject-above" 2 "--reject-above must be in 0..1e6" -- "$tools/mien-asm-fit" --model "$model" --out "$work/o" --reject-above -1 "$sample"
# astronaut's first face would be astronaut_0.pts: the annotation of the input astronaut_0.png.
mkdir -p "$work/numbered" && cp "$sample" "$work/numbered/" && cp "$sample" "$work/numbered/astronaut_0.png" &&
  cp "$work/fit/astronaut.pts" "$work/numbered/astronaut_0.pts"
check "--all-faces onto a numbered input" 2 "would replace the input" -- "$tools/mien-asm-fit" --model "$model" --out "$work/numbered" --all-faces "$work/numbered/astronaut.png" "$work/numbered/astronaut_0.png"

# An imglab set with two annotated faces in one image: both are fitted, named by their index,
# evaluated, and written back as imglab.
python3 - "$work/fit/astronaut.pts" "$abs_sample" "$work/two.xml" <<'PY'
import sys
pts = [l.split() for l in open(sys.argv[1])]
pts = [(float(x) - 1, float(y) - 1) for x, y in (p for p in pts if len(p) == 2 and p[0][0] in '0123456789')]
def box(dx):
    xs = [x + dx for x, _ in pts]; ys = [y for _, y in pts]
    parts = ''.join("<part name='%02d' x='%d' y='%d'/>" % (i, round(x + dx), round(y)) for i, (x, y) in enumerate(pts))
    return "<box top='%d' left='%d' width='%d' height='%d'>%s</box>" % (min(ys), min(xs), max(xs) - min(xs), max(ys) - min(ys), parts)
open(sys.argv[3], 'w').write("<dataset><images><image file='%s'>%s%s</image></images></dataset>" % (sys.argv[2], box(0), box(40)))
PY
check "fit an imglab set's every face" 0 "fitted 2 of 2" -- "$tools/mien-asm-fit" --model "$model" --out "$work/xmlfit" --list "$work/two.xml" --box-from-pts --imglab "$work/xmlfit.xml"
expect_file "$work/xmlfit/astronaut_0.pts"
expect_file "$work/xmlfit/astronaut_1.pts"
[ "$(grep -c '<box ' "$work/xmlfit.xml")" = 2 ] && [ "$(grep -c '<image ' "$work/xmlfit.xml")" = 1 ] && ok ||
  fail "the predictions' imglab XML does not hold one image with two boxes"
check "evaluate an imglab set's every face" 0 "faces: 2" -- "$tools/mien-eval" landmarks --truth "$work/two.xml" --pred "$work/xmlfit" --out "$work/xmleval"
check "the predictions' imglab XML is a dataset" 0 "fitted 2 of 2" -- "$tools/mien-asm-fit" --model "$model" --out "$work/xmlfit2" --list "$work/xmlfit.xml" --box-from-pts

# Bad images: the batch goes on, names each failure, exits 3.
printf 'not an image' > "$work/text.jpg"
head -c 3000 "$src/data/samples/astronaut.png" > "$work/cut.png"
printf '\xff\xd8\xff\xe0 partial jpeg' > "$work/cutjpeg.jpg"
"$tools/mien-asm-fit" --help >/dev/null
python3 - "$work/blank.png" <<'PY' 2>/dev/null || cp "$sample" "$work/blank.png"
import sys, zlib, struct
w = h = 64
raw = b''.join(b'\x00' + b'\x80' * w for _ in range(h))
def chunk(t, d): return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d) & 0xffffffff)
open(sys.argv[1], 'wb').write(b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', w, h, 8, 0, 0, 0, 0)) + chunk(b'IDAT', zlib.compress(raw)) + chunk(b'IEND', b''))
PY
check "fit batch with bad items" 3 "$work/missing.png: cannot read image: no such file" -- \
  "$tools/mien-asm-fit" --model "$model" --out "$work/batch" "$sample" "$work/missing.png" "$work/text.jpg" "$work/cut.png" "$work/cutjpeg.jpg" "$work/blank.png"
for needle in "$work/text.jpg: not a readable image" "$work/cut.png: corrupt PNG: truncated" "$work/cutjpeg.jpg: truncated JPEG" "$work/blank.png: no face found" "fitted 1 of 6"; do
  grep -qF -- "$needle" "$work/out.txt" "$work/err.txt" && passes=$((passes + 1)) || { echo "FAIL batch lacks '$needle'"; failures=$((failures + 1)); }
done
expect_file "$work/batch/astronaut.pts"
grep -q "libpng" "$work/err.txt" && fail "libpng spoke beside the tool: $(grep libpng "$work/err.txt")" || ok

# Bad models.
check "missing model" 1 "$work/nope.yml: cannot open model: no such file" -- "$tools/mien-asm-fit" --model "$work/nope.yml" --out "$work/o" "$sample"
head -c 20000 "$model" > "$work/truncated.yml"
check "truncated model" 1 "$work/truncated.yml" -- "$tools/mien-asm-fit" --model "$work/truncated.yml" --out "$work/o" "$sample"
check "foreign model" 1 "format is 'mien.scheme'" -- "$tools/mien-asm-fit" --model "$src/models/schemes/ibug68.yml" --out "$work/o" "$sample"
sed 's/^format_version: 1/format_version: 99/' "$model" > "$work/newer.yml"
check "newer model" 1 "format_version 99" -- "$tools/mien-asm-fit" --model "$work/newer.yml" --out "$work/o" "$sample"

# Unwritable output: --out is a file.
touch "$work/afile"
check "output is a file" 1 "$work/afile: cannot write outputs" -- "$tools/mien-asm-fit" --model "$model" --out "$work/afile" "$sample"

# Output never overwrites input: fitting into the folder that holds the image's .pts.
mkdir -p "$work/inplace" && cp "$sample" "$work/inplace/" && cp "$work/fit/astronaut.pts" "$work/inplace/"
before=$(md5sum < "$work/inplace/astronaut.pts")
check "refuse to overwrite input" 2 "refusing to overwrite" -- "$tools/mien-asm-fit" --model "$model" --out "$work/inplace" --list "$work/inplace" --box-from-pts
[ "$(md5sum < "$work/inplace/astronaut.pts")" = "$before" ] && passes=$((passes + 1)) || { echo "FAIL input .pts changed"; failures=$((failures + 1)); }

# Progress in a log (stderr not a terminal): the stage, then lines with count, rate and ETA.
MIEN_PROGRESS_SECONDS=0 "$tools/mien-asm-fit" --model "$model" --out "$work/progress" "$sample" \
  "$src/data/samples/london_010_neutral.jpg" >/dev/null 2>"$work/progress.txt"
grep -q '^mien-asm-fit: fitting (2)$' "$work/progress.txt" &&
  grep -Eq '^mien-asm-fit: fitting 2/2, [0-9.]+/s, [0-9]+s elapsed, ETA [0-9]+s$' "$work/progress.txt" && ok ||
  { fail "progress lines in a log"; cat "$work/progress.txt"; }

# Evaluation: a perfect prediction has NME 0; a bad truth file is named.
mkdir -p "$work/truth" && cp "$sample" "$work/truth/" && cp "$work/fit/astronaut.pts" "$work/truth/"
check "eval perfect" 0 "mean 0.0000" -- "$tools/mien-eval" landmarks --truth "$work/truth" --pred "$work/fit" --out "$work/eval"
for f in report.json summary.csv per_image.csv per_point.csv ced.csv ced.png ced.svg; do expect_file "$work/eval/$f"; done
grep -q '"commit"' "$work/eval/report.json" && grep -q '"inputs"' "$work/eval/report.json" && ok || fail "eval report.json has no run header"
[ "$(wc -l < "$work/eval/per_point.csv")" = 69 ] && ok || fail "per_point.csv: not a row per point"
check "eval 51 points, other thresholds" 0 "failure rate: 0.0000 at 0.03, 0.0000 at 0.05" -- "$tools/mien-eval" landmarks \
  --truth "$work/truth" --pred "$work/fit" --points 51 --norm box-area --thresholds 0.03,0.05 --out "$work/eval51"
grep -q '"auc_0.03"' "$work/eval51/report.json" && ok || fail "eval report.json lacks the asked threshold"
check "eval an unknown subset" 2 "has no point subset '50' (it has: all, 49, 51)" -- "$tools/mien-eval" landmarks \
  --truth "$work/truth" --pred "$work/fit" --points 50
check "eval a bad threshold" 2 "threshold '0.1x'" -- "$tools/mien-eval" landmarks \
  --truth "$work/truth" --pred "$work/fit" --thresholds 0.08,0.1x
mkdir -p "$work/truth67" && cp "$sample" "$work/truth67/"
head -n 70 "$work/fit/astronaut.pts" | sed 's/^n_points: 68/n_points: 67/' > "$work/truth67/astronaut.pts"; echo "}" >> "$work/truth67/astronaut.pts"
check "eval 67-point truth" 1 "has 67 points, expected 68" -- "$tools/mien-eval" landmarks --truth "$work/truth67" --pred "$work/fit"
mkdir -p "$work/truthnan" && cp "$sample" "$work/truthnan/"
sed '4s/.*/nan 12/' "$work/fit/astronaut.pts" > "$work/truthnan/astronaut.pts"
check "eval NaN truth" 1 "$work/truthnan/astronaut.pts:4:" -- "$tools/mien-eval" landmarks --truth "$work/truthnan" --pred "$work/fit"
check "eval missing pred folder" 1 "predictions folder does not exist" -- "$tools/mien-eval" landmarks --truth "$work/truth" --pred "$work/none"

# Training end to end on two images (the sample and its fitted points, mirrored).
mkdir -p "$work/train" && cp "$sample" "$work/train/a.png" && cp "$work/fit/astronaut.pts" "$work/train/a.pts"
cp "$sample" "$work/train/b.png" && cp "$work/fit/astronaut.pts" "$work/train/b.pts"
printf 'broken' > "$work/train/c.png" && cp "$work/fit/astronaut.pts" "$work/train/c.pts"
check "train small (one image skipped: exit 3)" 3 "skipped: $work/train/c.png" -- "$tools/mien-asm-train" --data "$work/train" --mirror --out "$work/small.yml" --quiet
expect_file "$work/small.yml"
check "train refuses to overwrite input" 2 "refusing to overwrite" -- "$tools/mien-asm-train" --data "$work/train" --out "$work/train/a.pts" --quiet

# Regressions (issue "Reliability"): a tiny axis range once made the tick loop endless; a
# negative thread count was accepted.
printf 'nme,fraction\n0,0\n1e-21,1\n' >"$work/tiny_ced.csv"
check "ced with a tiny axis ends" 0 "wrote" -- timeout 20 "$tools/mien-eval" ced --curve "t=$work/tiny_ced.csv" \
  --x-max 1e-20 --out "$work/tiny.png"
check "negative threads" 2 "--threads -3: must be >= 0" -- "$tools/mien-asm-fit" --out "$work/o" --threads -3 "$sample"

# Outputs never replace inputs: the annotation beside an image, the image itself as a report,
# and two images of one stem.
mkdir -p "$work/annotated" "$work/a" "$work/b"
cp "$sample" "$work/annotated/x.png"
printf 'version: 1\nn_points: 1\n{\n1 2\n}\n' >"$work/annotated/x.pts"
cp "$work/annotated/x.pts" "$work/x.pts.orig"
check "fit refuses to overwrite the .pts beside its image" 2 "refusing to overwrite" -- \
  "$tools/mien-asm-fit" --out "$work/annotated" "$work/annotated/x.png"
cmp -s "$work/annotated/x.pts" "$work/x.pts.orig" && ok || fail "the annotation was changed"
check "fit refuses a report onto its input" 2 "refusing to overwrite" -- \
  "$tools/mien-asm-fit" --out "$work/o9" --report "$work/annotated/x.png" "$work/annotated/x.png"
cp "$sample" "$work/a/same.png" && cp "$sample" "$work/b/same.png"
check "fit refuses two inputs of one stem" 2 "share the name 'same'" -- \
  "$tools/mien-asm-fit" --out "$work/o10" "$work/a/same.png" "$work/b/same.png"
# Values that pass a naive check but make garbage.
check "fit with an infinite prior" 2 "prior_px out of range: inf" -- \
  "$tools/mien-asm-fit" --out "$work/o11" --prior inf "$sample"

# 22 bytes that made OpenCV's YAML parser loop forever: every loader refuses them at once.
printf '%%YAML:1.0\n  -_\n xx -:\n' >"$work/hang.yml"
check "a hostile model file ends" 1 "not valid YAML" -- timeout 20 "$tools/mien-asm-fit" --model "$work/hang.yml" \
  --out "$work/o13" "$sample"
check "a hostile FAP table ends" 1 "not valid YAML" -- timeout 20 "$tools/mien-portrait" --fap "$work/hang.yml" \
  --out "$work/o14" "$sample"
check "a hostile scheme ends" 1 "not valid YAML" -- timeout 20 "$tools/mien-fap-learn" --scheme "$work/hang.yml" \
  --table1 "$work/t.csv"

# Output locations are checked before the work, not at its end.
check "train into a missing folder fails at once" 1 "does not exist" -- "$tools/mien-asm-train" \
  --data "$work/train" --out "$work/no/such/folder/m.yml" --quiet
check "learn into a missing folder fails at once" 1 "does not exist" -- "$tools/mien-fap-learn" \
  --scheme ibug68 --table1 "$work/no/such/folder/t.csv"

finish
