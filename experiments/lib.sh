# Sourced by every experiments/*/run.sh as `source "$(dirname "$0")/../lib.sh" "$@"` with the
# run's arguments DATA OUT: sets $root (the repository), $data, $out (the experiment's output
# folder, made with an empty commands.txt), $cfg (the experiment's config.cfg); the tools, a
# logged command runner, CSV -> HTML.
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# DATA made absolute: the lists the experiments write name images by it, and a list's relative
# paths are read relative to the list's own folder.
[ -d "$1" ] || { echo "$(basename "$(dirname "$0")"): no data folder '$1'" >&2; exit 2; }
data=$(cd "$1" && pwd) out=$2
cfg="$(cd "$(dirname "$0")" && pwd)/config.cfg"
mkdir -p "$out" && : >"$out/commands.txt"
tools=${MIEN_TOOLS:-$root/build/tools}
reduced=${MIEN_REDUCED:-0}  # 1: a small configuration for the data test

experiment=$(basename "$(dirname "$0")")
step=0
exec 3>&2  # the run's stderr: step lines stay out of the files a command's stderr goes to

# Runs a command, says on stderr which step of which experiment it is, and records it (relative
# to the output folder) in commands.txt.
run() {
  step=$((step + 1))
  local what
  what=$(echo "$*" | sed -e "s|$root/||g" -e "s|\.partial/|/|g")
  echo "$what" >>"$out/commands.txt"
  local shown=${what#build/tools/}
  echo "reproduce: $experiment: step $step: ${shown:0:110}" >&3
  "$@"
}

# A CSV file (no quoted fields) as an HTML table, for reading: headers in words (underscores as
# spaces, abbreviations spelled as the field writes them) and numbers rounded (4 decimals below
# 100, 1 above; integers and text as they are).
csv_table() {
  awk -F, 'function header(h) {
      gsub(/_/, " ", h)
      gsub(/mean abs t/, "mean |T|", h); gsub(/(^| )nme( |$)/, " NME ", h); gsub(/auc /, "AUC@", h); gsub(/auc/, "AUC", h)
      gsub(/ssim/, "SSIM", h); gsub(/psnr/, "PSNR", h); gsub(/fapu/, "FAPU", h); gsub(/ mu x\/mu y/, " mu_x/mu_y", h)
      gsub(/failure /, "failures > ", h); gsub(/^ +| +$/, "", h)
      return h
    }
    function cell(v,  a) {  # a <td>, numbers right-aligned
      if (v !~ /^-?[0-9]*\.?[0-9]+([eE][-+]?[0-9]+)?$/) return "<td>" v "</td>"
      if (v !~ /^-?[0-9]+$/) {
        a = v < 0 ? -v : v
        v = sprintf(a >= 100 ? "%.1f" : "%.4f", v)
        if (v ~ /^-0\.0+$/) v = substr(v, 2)
      }
      return "<td class=\"n\">" v "</td>"
    }
    BEGIN { print "<table>" }
    NR == 1 { printf "<tr>"; for (i = 1; i <= NF; i++) printf "<th>%s</th>", header($i); print "</tr>"; next }
    { printf "<tr>"; for (i = 1; i <= NF; i++) printf "%s", cell($i); print "</tr>" }
    END { print "</table>" }' "$1"
}

# The commands of this experiment as an HTML block.
commands_html() {
  echo "<details><summary>commands</summary><pre>"
  sed -e 's/&/\&amp;/g' -e 's/</\&lt;/g' "$out/commands.txt"
  echo "</pre></details>"
}
