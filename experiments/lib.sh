# Sourced by every experiments/*/run.sh as `source "$(dirname "$0")/../lib.sh" "$@"` with the
# run's arguments DATA OUT: sets $root (the repository), $data, $out (the experiment's output
# folder, made with an empty commands.txt), $cfg (the experiment's config.cfg); the tools, a
# logged command runner, CSV -> HTML.
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
data=$1 out=$2
cfg="$(cd "$(dirname "$0")" && pwd)/config.cfg"
mkdir -p "$out" && : >"$out/commands.txt"
tools=${MIEN_TOOLS:-$root/build/tools}
reduced=${MIEN_REDUCED:-0}  # 1: a small configuration for the data test

# Runs a command and records it (relative to the output folder) in commands.txt.
run() {
  echo "$*" | sed -e "s|$root/||g" -e "s|\.partial/|/|g" >>"$out/commands.txt"
  "$@"
}

# A CSV file (no quoted fields) as an HTML table.
csv_table() {
  awk -F, 'BEGIN { print "<table>" }
    NR == 1 { printf "<tr>"; for (i = 1; i <= NF; i++) printf "<th>%s</th>", $i; print "</tr>"; next }
    { printf "<tr>"; for (i = 1; i <= NF; i++) printf "<td>%s</td>", $i; print "</tr>" }
    END { print "</table>" }' "$1"
}

# The commands of this experiment as an HTML block.
commands_html() {
  echo "<details><summary>commands</summary><pre>"
  sed -e 's/&/\&amp;/g' -e 's/</\&lt;/g' "$out/commands.txt"
  echo "</pre></details>"
}
