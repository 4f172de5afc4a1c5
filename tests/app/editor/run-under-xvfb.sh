#!/usr/bin/env bash
# Runs a GUI test binary on a private virtual X server (xcb, Mesa llvmpipe).
# Listing tests needs no display.
for a in "$@"; do
  if [ "$a" = "--gtest_list_tests" ]; then exec "$@"; fi
done
export QT_QPA_PLATFORM=xcb
# SKINGRAPH_TEST_PRELOAD: libraries preloaded into the test (and the editors it
# starts), not into the X server (scripts/sanitize.sh keeps Mesa's driver loaded).
if [ -n "${SKINGRAPH_TEST_PRELOAD:-}" ]; then
  exec xvfb-run -a -s "-screen 0 1920x1080x24 -nolisten tcp" env LD_PRELOAD="$SKINGRAPH_TEST_PRELOAD" "$@"
fi
exec xvfb-run -a -s "-screen 0 1920x1080x24 -nolisten tcp" "$@"
