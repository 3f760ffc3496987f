#!/bin/sh
# C format check (`make lint`, `make -C c format-check`): every C file under c/ must be what
# clang-format makes of it with the repository's .clang-format, except the files listed in
# c/tools/format_pending.txt, which are not reformatted yet. A listed file that is already
# formatted fails the check too, so the list only shrinks: after `clang-format -i FILE`,
# delete its line. CLANG_FORMAT picks the binary (default clang-format; CI installs Debian
# bookworm's clang-format 14, and other major versions may format a few constructs
# differently).
set -eu
cd "$(dirname "$0")/.."
CF=${CLANG_FORMAT:-clang-format}
if ! command -v "$CF" >/dev/null 2>&1; then
    echo "format check: $CF not found (apt-get install clang-format)" >&2
    exit 1
fi
pending=$(grep -v '^#' tools/format_pending.txt | grep -v '^$' || true)
bad=""
done_pending=""
for f in $(find src include tests tools examples fuzz -name '*.[ch]' | LC_ALL=C sort); do
    listed=0
    for p in $pending; do
        [ "$p" = "$f" ] && listed=1
    done
    if "$CF" --style=file --dry-run --Werror "$f" >/dev/null 2>&1; then
        [ $listed = 1 ] && done_pending="$done_pending $f"
    else
        [ $listed = 0 ] && bad="$bad $f"
    fi
done
for p in $pending; do
    [ -f "$p" ] || { echo "format check: c/tools/format_pending.txt lists $p, which does not exist" >&2; exit 1; }
done
status=0
if [ -n "$bad" ]; then
    echo "format check: not clang-formatted (run: cd c && $CF -i$bad):" >&2
    for f in $bad; do echo "  c/$f" >&2; done
    status=1
fi
if [ -n "$done_pending" ]; then
    echo "format check: now formatted, delete from c/tools/format_pending.txt:$done_pending" >&2
    status=1
fi
[ $status = 0 ] && echo "format check: $($CF --version | sed 's/.*version \([0-9.]*\).*/clang-format \1/'), all C files formatted ($(echo "$pending" | grep -c . || true) pending)"
exit $status
