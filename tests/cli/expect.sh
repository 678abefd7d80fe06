#!/usr/bin/env bash
# expect.sh RC REGEX [NOT_REGEX] -- COMMAND...: runs COMMAND, passes when its exit status is RC,
# its output (stdout + stderr) matches the extended regex REGEX and (if given, non-empty) does
# not match NOT_REGEX.
set -u
rc_want=$1 regex=$2
shift 2
not_regex=""
if [ "$1" != "--" ]; then not_regex=$1; shift; fi
shift
out=$("$@" 2>&1)
rc=$?
printf '%s\n' "$out"
echo "expect.sh: exit status $rc (want $rc_want)"
[ "$rc" -eq "$rc_want" ] || { echo "expect.sh: FAIL: exit status"; exit 1; }
printf '%s\n' "$out" | grep -Eq -- "$regex" || { echo "expect.sh: FAIL: no match for /$regex/"; exit 1; }
if [ -n "$not_regex" ] && printf '%s\n' "$out" | grep -Eq -- "$not_regex"; then
  echo "expect.sh: FAIL: output matches /$not_regex/"
  exit 1
fi
echo "expect.sh: ok"
