#!/bin/sh
# Unpack Debian 11's C library (glibc 2.31, older than the 2.35 the host compiler's binaries
# need) into DIR, for the test that loads the FMUs' linux64 binaries with an older glibc
# (tests/test_fmu_platforms.py). Needs apt-get and Debian's archive; nothing is installed on
# the system: a private apt list in a temporary folder, then dpkg -x.
#   fmu/old-glibc.sh [DIR]      (default: ${XDG_CACHE_HOME:-$HOME/.cache}/twin/debian11-glibc)
set -eu
dir=${1:-${XDG_CACHE_HOME:-$HOME/.cache}/twin/debian11-glibc}
if [ -x "$dir/lib/x86_64-linux-gnu/ld-linux-x86-64.so.2" ]; then
    echo "$dir: already there"
    exit 0
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/lists/partial" "$tmp/cache/archives/partial"
echo "deb [signed-by=/usr/share/keyrings/debian-archive-keyring.gpg] http://deb.debian.org/debian bullseye main" >"$tmp/sources.list"
apt="-o Dir::Etc::SourceList=$tmp/sources.list -o Dir::Etc::SourceParts=/dev/null -o Dir::State::Lists=$tmp/lists -o Dir::Cache=$tmp/cache -o Debug::NoLocking=1 -o APT::Sandbox::User=root"
# shellcheck disable=SC2086
apt-get $apt -qq update
# shellcheck disable=SC2086
(cd "$tmp" && apt-get $apt -qq download libc6/bullseye)
mkdir -p "$dir"
dpkg -x "$tmp"/libc6_*.deb "$dir"
echo "$dir: Debian 11 libc6 ($(basename "$tmp"/libc6_*.deb))"
