#!/usr/bin/env bash
# doc/parameters.md must show what `gyre --print-parameters` prints now:
# otherwise say how to regenerate it.
# usage: check_parameter_doc.sh GYRE doc/parameters.md
set -euo pipefail
gyre=$1
doc=$2
if ! diff <("$gyre" --print-parameters) <(sed -n '/^```$/,/^```$/p' "$doc" | sed '1d;$d') > /dev/null; then
  echo "$doc is out of date: run scripts/make-parameter-doc.sh" >&2
  diff <("$gyre" --print-parameters) <(sed -n '/^```$/,/^```$/p' "$doc" | sed '1d;$d') | head -20 >&2
  exit 1
fi
echo "$doc matches gyre --print-parameters"
