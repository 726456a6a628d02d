#!/usr/bin/env bash
# Usage: check_every_case_runs.sh UNIT_TESTS FILTER
# Fails, naming them, if UNIT_TESTS holds GoogleTest cases that FILTER (the
# union of the ctest entries' --gtest_filter patterns) does not select.
# GoogleTest itself does the matching, so the patterns mean what they mean
# to the entries.
set -euo pipefail
binary=$1
filter=$2
list() { # "Suite.case" per line
  "$binary" --gtest_list_tests "$@" | awk '/^[^ ]/ {suite = $1} /^  / {print suite $1}'
}
all=$(list | sort)
covered=$(list --gtest_filter="$filter" | sort)
missing=$(comm -23 <(echo "$all") <(echo "$covered"))
n_all=$(echo "$all" | grep -c .)
if [ -n "$missing" ]; then
  echo "GoogleTest cases that no ctest entry runs:"
  echo "$missing"
  exit 1
fi
echo "all $n_all GoogleTest cases run under a ctest entry"
