#!/usr/bin/env bash
# Installs those of the given Debian packages that are missing (--no-install-recommends, as root
# or through sudo) and says what it installed and how long it took; does nothing when all are
# installed. Used by setup.sh, test.sh, check_format.sh and the clang-tree scripts.
#   bash scripts/install_packages.sh PACKAGE...
set -euo pipefail
missing=()
for package in "$@"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" ||
    missing+=("$package")
done
if ((${#missing[@]} == 0)); then exit 0; fi
echo "installing ${#missing[@]} Debian packages and their dependencies: ${missing[*]}" >&2
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
started=$(date +%s)
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends \
  "${missing[@]}" >/dev/null
echo "installed ${missing[*]} in $(($(date +%s) - started)) s" >&2
