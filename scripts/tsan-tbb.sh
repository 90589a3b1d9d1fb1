#!/usr/bin/env bash
# Builds Debian's own oneTBB source (the version libtbb-dev holds) with ThreadSanitizer, so
# that a TSan run sees the synchronisation of TBB's task hand-offs instead of reporting every
# one as a race. Prints the install prefix; builds only once (out/tsan-tbb/).
#
#   scripts/tsan-tbb.sh             # used by scripts/sanitize.sh thread
#
# The source comes from Debian's deb-src archive (a deb-src entry for bookworm is added to
# /etc/apt/sources.list.d when there is none). The library keeps Debian's soname, so with
# LD_LIBRARY_PATH pointing at it every user of TBB in the process (the project, Embree,
# OpenVDB) loads the instrumented one.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
dest="$root/out/tsan-tbb"
prefix="$dest/install"
if [ -f "$prefix/lib/libtbb.so.12" ] && [ -d "$prefix/lib/cmake/TBB" ]; then
  echo "$prefix"
  exit 0
fi
log="$dest/build.log"
mkdir -p "$dest"
: > "$log"

if ! apt-get source --print-uris onetbb > /dev/null 2>&1; then
  echo "tsan-tbb: adding a deb-src entry for Debian bookworm" >&2
  cat > /etc/apt/sources.list.d/ears-deb-src.sources << 'EOF'
Types: deb-src
URIs: http://deb.debian.org/debian
Suites: bookworm
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
EOF
  apt-get update -qq >> "$log" 2>&1
fi
command -v dpkg-source > /dev/null || apt-get install -y -qq dpkg-dev >> "$log" 2>&1

src="$(find "$dest/src" -maxdepth 1 -type d -name 'onetbb-*' 2>/dev/null | head -n 1 || true)"
if [ -z "$src" ]; then
  mkdir -p "$dest/src"
  (cd "$dest/src" && apt-get source -qq onetbb >> "$log" 2>&1)
  src="$(find "$dest/src" -maxdepth 1 -type d -name 'onetbb-*' | head -n 1)"
fi
[ -n "$src" ] || { echo "tsan-tbb: could not fetch the onetbb source (see $log)" >&2; exit 1; }

echo "tsan-tbb: building $(basename "$src") with -fsanitize=thread (a few minutes)" >&2
cmake -S "$src" -B "$dest/build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTBB_TEST=OFF \
  -DTBB_EXAMPLES=OFF -DTBB_STRICT=OFF -DTBB_SANITIZE=thread \
  -DCMAKE_INSTALL_PREFIX="$prefix" >> "$log" 2>&1
cmake --build "$dest/build" -j"$(nproc)" >> "$log" 2>&1
cmake --install "$dest/build" >> "$log" 2>&1
echo "$prefix"
