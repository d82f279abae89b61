#!/usr/bin/env bash
# Writes racsim's man page, racsim.1.gz, from `racsim --help`, `racsim --version` and every
# command's `racsim <command> --help` (help2man, Debian's help2man package): the page says what
# the executable says, for the version it was built from.
#   usage: make_manpage.sh RACSIM OUTPUT.1.gz
set -euo pipefail
racsim=$1 out=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# roff: a literal backslash is \e; a line may not start with . or ' (a request)
roff() { sed -e 's/\\/\\e/g' -e "s/^\([.']\)/\\\\\&\1/"; }
commands=$("$racsim" --help | sed -n '/^commands:/,/^$/{s/^  \([a-z][a-z]*\) .*/\1/p}')
[ -n "$commands" ] || { echo "make_manpage.sh: no command in '$racsim --help'" >&2; exit 1; }
{
  echo "[COMMANDS]"
  for c in $commands; do
    echo ".SS racsim $c"
    echo ".nf"
    "$racsim" "$c" --help | roff
    echo ".fi"
  done
  echo "[FILES]"
  echo ".TP"
  echo "/usr/share/racsim/scenarios"
  echo "the thesis cases (thesis/) and the serial arms (serial/), ready to run"
  echo ".TP"
  echo "/usr/share/racsim/scripts"
  echo "plotting and sweep scripts (plot_run.py, plot_sweep.py, plot_ablation.py, six_dof_ablation.py, parallel_sweep.sh, slurm_sweep.sh)"
  echo ".TP"
  echo "/usr/share/doc/racsim"
  echo "the documentation: scenario keys (scenario.md), output files (output.md), sweeps, bounds, analysis"
  echo "[SEE ALSO]"
  echo "h5dump(1), parallel(1)"
} > "$tmp/include"
# The page's date: $SOURCE_DATE_EPOCH when set (the build gives the commit's date: a reproducible page).
help2man --locale=C.UTF-8 --no-info --no-discard-stderr --section 1 \
  --name "simulate robust adaptive trajectory control of robot manipulators" \
  --include "$tmp/include" --output "$tmp/racsim.1" "$racsim"
gzip -9n -c "$tmp/racsim.1" > "$out"
