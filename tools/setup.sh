#!/usr/bin/env bash
# Installs the Debian 12 packages radavoid needs, only when they are missing.
# Idempotent: safe to run before every build. Called by tools/demo.sh,
# tools/test.sh and .ci/run. Needs root (or sudo) only when something is missing.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "${here}/.." && pwd)"

packages=(
  cmake make g++ googletest libgtest-dev
  gcc-arm-none-eabi libstdc++-arm-none-eabi-newlib libnewlib-arm-none-eabi
  binutils-arm-none-eabi qemu-system-arm
  libeigen3-dev dpkg-dev
  clang libclang-rt-14-dev clang-format xxd
  libplplot-dev plplot-driver-cairo
)

as_root() {
  if [[ "$(id -u)" -eq 0 ]]; then "$@"; else sudo "$@"; fi
}

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "${p}" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("${p}")
  fi
done

apt_updated=0
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  as_root apt-get update -qq
  apt_updated=1
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# libccd is built from Debian's source package for the host and the targets
# alike (toolchain/libccd.cmake; no libccd-dev). The source is unpacked once
# into .deps/ (git-ignored).
ccd_dir="${repo}/.deps/libccd-src"
if [[ ! -f "${ccd_dir}/src/ccd.c" ]]; then
  src_list=/etc/apt/sources.list.d/radavoid-deb-src.sources
  if ! grep -rqs "^Types:.*deb-src\|^deb-src" /etc/apt/sources.list /etc/apt/sources.list.d/; then
    echo "setup: adding a deb-src entry in ${src_list}"
    as_root tee "${src_list}" >/dev/null <<'SRC'
Types: deb-src
URIs: http://deb.debian.org/debian
Suites: bookworm
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SRC
    apt_updated=0
  fi
  if ((apt_updated == 0)); then as_root apt-get update -qq; fi
  tmp="$(mktemp -d)"
  (cd "${tmp}" && apt-get source -qq libccd >/dev/null 2>&1 || apt-get source libccd)
  src="$(find "${tmp}" -maxdepth 1 -type d -name 'libccd-*' | head -n1)"
  if [[ -z "${src}" || ! -f "${src}/src/ccd.c" ]]; then
    echo "setup: apt-get source libccd did not give a source tree" >&2
    exit 1
  fi
  mkdir -p "${repo}/.deps"
  rm -rf "${ccd_dir}"
  mv "${src}" "${ccd_dir}"
  rm -rf "${tmp}"
  echo "setup: libccd source in ${ccd_dir}"
fi
