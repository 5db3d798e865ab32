#!/usr/bin/env bash
# Make sure the system tools some tests need are installed (Debian's packages, as root):
# chromium for the browser tests, bwrap (bubblewrap) for the grader's sandbox tests, poppler-utils
# (pdfinfo, pdftotext, pdftoppm, pdfimages) for the PDF's test.
# Never fails: without them those tests skip, except under CI=true, where they fail.
missing=()
command -v chromium >/dev/null 2>&1 || missing+=(chromium)
command -v bwrap >/dev/null 2>&1 || missing+=(bubblewrap)
command -v pdftoppm >/dev/null 2>&1 || missing+=(poppler-utils)
[ ${#missing[@]} = 0 ] && exit 0
if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
  echo "ensure_tools: installing Debian's ${missing[*]} for the tests..."
  (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}") >/dev/null 2>&1 \
    || echo "ensure_tools: could not install ${missing[*]}; the tests that need them will not run." >&2
else
  echo "ensure_tools: ${missing[*]} missing, and cannot be installed here (needs root and apt-get); the tests that need them will skip." >&2
fi
exit 0
