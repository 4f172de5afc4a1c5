#!/usr/bin/env bash
# Runs a GUI test binary on a private virtual X server (xcb, Mesa llvmpipe).
# Listing tests needs no display.
for a in "$@"; do
  if [ "$a" = "--gtest_list_tests" ]; then exec "$@"; fi
done
export QT_QPA_PLATFORM=xcb
exec xvfb-run -a -s "-screen 0 1920x1080x24 -nolisten tcp" "$@"
