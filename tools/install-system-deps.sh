#!/bin/sh
# Install the system packages listed in tools/system-packages.txt that are not there yet.
# Used by `make test` (first, before anything slow) and by .ci/run.
#
#   tools/install-system-deps.sh            install what is missing (apt-get as root, or sudo -n)
#   tools/install-system-deps.sh --check    only say what is missing (exit 1 if anything is)
#
# Without apt-get, or without root and a password-less sudo, nothing is installed: one line
# names the missing packages and the command that installs them, and the exit status is 1.
# DJIR_PACKAGES=FILE reads another list (the tests use this).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
list=${DJIR_PACKAGES:-$here/system-packages.txt}
check_only=0
[ "${1:-}" = "--check" ] && check_only=1

present() { # present PROBE
    case $1 in
    py:*) python3 -c "import ${1#py:}" >/dev/null 2>&1 ;;
    /*)
        # shellcheck disable=SC2086 # the probe may be a glob
        set -- $1
        [ -e "$1" ]
        ;;
    *) command -v "$1" >/dev/null 2>&1 ;;
    esac
}

missing=""
while read -r pkg probe _rest; do
    case $pkg in '' | '#'*) continue ;; esac
    present "$probe" || missing="$missing $pkg"
done <"$list"
missing=${missing# }
[ -z "$missing" ] && exit 0

cmd="apt-get install -y --no-install-recommends $missing"
if [ $check_only = 0 ] && command -v apt-get >/dev/null 2>&1; then
    if [ "$(id -u)" = 0 ]; then
        sudo=""
    elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
        sudo="sudo"
    else
        sudo=none
    fi
    if [ "$sudo" != none ]; then
        echo "installing system packages: $missing" >&2
        export DEBIAN_FRONTEND=noninteractive
        $sudo apt-get -o DPkg::Lock::Timeout=600 update -qq >/dev/null
        # shellcheck disable=SC2086
        $sudo apt-get -o DPkg::Lock::Timeout=600 install -y -qq --no-install-recommends $missing >/dev/null
        exit 0
    fi
fi
if command -v apt-get >/dev/null 2>&1; then
    echo "missing system packages: $missing; install them with: sudo $cmd" >&2
else
    echo "missing system packages (Debian names): $missing; see README.md, Prerequisites, for this platform" >&2
fi
exit 1
