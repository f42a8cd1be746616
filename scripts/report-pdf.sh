#!/usr/bin/env bash
# Compiles DIR/report.tex (written by `bench-suite report`) into DIR/report.pdf and checks
# that every table (DIR/tables/*.tex) and figure (DIR/figures/*.png) went into it.
#   scripts/report-pdf.sh [DIR]        (default: reports)
set -euo pipefail
dir="${1:-reports}"
command -v pdflatex >/dev/null || { echo "report-pdf: no pdflatex (make tex-setup installs Debian's texlive)" >&2; exit 1; }
[ -s "$dir/report.tex" ] || { echo "report-pdf: $dir/report.tex is missing: run bench-suite report first" >&2; exit 1; }
cd "$dir"
if ! pdflatex -interaction=nonstopmode -halt-on-error report.tex >/dev/null; then
  grep -A5 '^!' report.log >&2 || tail -20 report.log >&2
  echo "report-pdf: $dir/report.tex does not compile" >&2
  exit 1
fi
# pdflatex's log names every file it read (wrapping lines at 79 characters); the tables and
# figures must all be among them.
log=$(tr -d '\n' < report.log)
missing=0
for f in tables/*.tex figures/*.png; do
  [ -e "$f" ] || continue
  case "$log" in *"$f"*) ;; *) echo "report-pdf: $f is not in the document" >&2; missing=$((missing + 1)) ;; esac
done
[ "$missing" = 0 ] || exit 1
# Nothing past the margins: no box overfull by more than 1 pt.
overfull=$(sed -n 's/^Overfull \\hbox (\([0-9.]*\)pt too wide).*/\1/p' report.log | awk '$1 > 1' | wc -l)
if [ "$overfull" != 0 ]; then
  grep -A1 '^Overfull \\hbox' report.log >&2
  echo "report-pdf: $overfull boxes run past the margin by more than 1 pt" >&2
  exit 1
fi
pages=$(sed -n 's/^Output written on report.pdf (\([0-9]*\) pages.*/\1/p' report.log)
echo "report-pdf: $dir/report.pdf, $pages pages, $(ls tables/*.tex | wc -l) tables and $(ls figures/*.png | wc -l) figures"
