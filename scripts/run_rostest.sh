#!/bin/bash
# SPDX-License-Identifier: MIT
# ctest wrapper for one rostest: `rostest --text` exits 0 even when its gtest fails, so
# run it without --text (its exit status is then right) and print the failures from the
# result XML, so that a failing test says why in ctest's output.
#   scripts/run_rostest.sh DEVEL_ENV_SH PACKAGE FILE.test
set -uo pipefail
ENV_SH="$1"; PKG="$2"; TEST="$3"
: "${ROS_HOME:=$(mktemp -d)}"; export ROS_HOME
rm -rf "$ROS_HOME/test_results"
"$ENV_SH" rostest "$PKG" "$TEST"
rc=$?
if [ $rc -ne 0 ]; then
  echo "---- failures (from $ROS_HOME/test_results) ----"
  find "$ROS_HOME/test_results" -name '*.xml' -exec grep -h -o 'failure message="[^"]*"' {} + 2>/dev/null \
    | sed 's/&#x0A;/\n/g; s/&quot;/"/g; s/&lt;/</g; s/&gt;/>/g; s/&amp;/\&/g' | head -80
fi
exit $rc
