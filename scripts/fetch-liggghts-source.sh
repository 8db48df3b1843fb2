#!/usr/bin/env bash
# Downloads Debian's pristine LIGGGHTS 3.8.0 tarball into DEST_DIR and checks its sha256.
# The deb-src entry is derived from this machine's own apt sources, inside a private
# apt configuration: the system's apt setup is read, never changed.
# Usage: fetch-liggghts-source.sh DEST_DIR
set -euo pipefail

dest=${1:?usage: fetch-liggghts-source.sh DEST_DIR}
tarball=liggghts_3.8.0+repack1.orig.tar.xz
sha256=c18721d9a870c5170f03b91e4f1ffe13335c66ed1f0ff2c64ebd3be91c37867a
mkdir -p "$dest"

if [ -f "$dest/$tarball" ] && echo "$sha256  $dest/$tarball" | sha256sum -c --status; then
  exit 0
fi

system_sources=/etc/apt/sources.list.d/debian.sources
if [ ! -r "$system_sources" ]; then
  echo "fetch-liggghts-source: $system_sources not found; cannot derive a deb-src entry." >&2
  echo "  Download $tarball by hand into $dest, or configure with -DLIGGGHTS_SOURCE_DIR=<LIGGGHTS-PUBLIC checkout>." >&2
  exit 1
fi

private=$(mktemp -d)
trap 'rm -rf "$private"' EXIT
mkdir -p "$private/sources.list.d" "$private/lists/partial" "$private/cache/archives/partial"
# Same mirrors, suites and keys as the system, but source indices.
sed -e 's/^Types:.*/Types: deb-src/' "$system_sources" > "$private/sources.list.d/debian-src.sources"

apt_opts=(
  -o "Dir::Etc::SourceList=/dev/null"
  -o "Dir::Etc::SourceParts=$private/sources.list.d"
  -o "Dir::State::Lists=$private/lists"
  -o "Dir::Cache=$private/cache"
  -o "Debug::NoLocking=1"
  -o "APT::Sandbox::User=root"
)
echo "fetch-liggghts-source: reading source indices through a private apt configuration"
apt-get "${apt_opts[@]}" update -qq
(cd "$dest" && apt-get "${apt_opts[@]}" source --download-only --tar-only liggghts)

if ! echo "$sha256  $dest/$tarball" | sha256sum -c --status; then
  echo "fetch-liggghts-source: $dest/$tarball does not have sha256 $sha256." >&2
  echo "  Delete it and retry, or configure with -DLIGGGHTS_SOURCE_DIR=<LIGGGHTS-PUBLIC checkout>." >&2
  exit 1
fi
