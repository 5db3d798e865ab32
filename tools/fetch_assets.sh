#!/usr/bin/env bash
# Fetch the book's offline assets from the npm registry into _static/vendor/ (not committed).
# MathJax 3 is the only thing the pages would otherwise load from a CDN. If npm or the
# registry is unavailable, the book falls back to the CDN (see _ext/offline_book.py).
set -euo pipefail
cd "$(dirname "$0")/.."
MATHJAX_VERSION=3.2.2
dest=_static/vendor/mathjax
[ -f "$dest/tex-mml-chtml.js" ] && exit 0
if ! command -v npm >/dev/null 2>&1; then
  echo "fetch_assets: npm not found; the book will load MathJax from its CDN (no offline math)." >&2
  exit 0
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
if ! (cd "$tmp" && npm pack --silent "mathjax@$MATHJAX_VERSION" >/dev/null 2>&1); then
  echo "fetch_assets: could not fetch mathjax@$MATHJAX_VERSION from the npm registry; using the CDN." >&2
  exit 0
fi
tar -xzf "$tmp"/mathjax-*.tgz -C "$tmp" package/es5/tex-mml-chtml.js package/es5/output/chtml/fonts/woff-v2
mkdir -p "$dest/output/chtml/fonts"
cp "$tmp/package/es5/tex-mml-chtml.js" "$dest/"
cp -r "$tmp/package/es5/output/chtml/fonts/woff-v2" "$dest/output/chtml/fonts/"
echo "fetch_assets: MathJax $MATHJAX_VERSION in $dest"
