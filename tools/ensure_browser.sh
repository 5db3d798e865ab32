#!/usr/bin/env bash
# Make sure a Chromium for the browser tests is installed (Debian's package, as root).
# Never fails: without a browser the browser tests skip, except under CI=true, where they fail.
command -v chromium >/dev/null 2>&1 && exit 0
if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
  echo "ensure_browser: installing Debian's chromium for the browser tests..."
  (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium) >/dev/null 2>&1 \
    || echo "ensure_browser: could not install chromium; the browser tests will not run." >&2
else
  echo "ensure_browser: no chromium, and cannot install it here (needs root and apt-get); the browser tests will skip." >&2
fi
exit 0
