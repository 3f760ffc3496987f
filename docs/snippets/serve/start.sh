#!/usr/bin/env bash
# Start djir serve in the background on a free port, find its URL, use it, stop it.
set -eu
cd "$(mktemp -d)"
djir serve --sim --http 127.0.0.1:0 > serve.out &
SERVER=$!
until [ -s serve.out ]; do sleep 0.1; done
URL=$(head -n 1 serve.out)          # the first line is the URL, e.g. http://127.0.0.1:8042/
echo "serving at $URL"
curl -sf "${URL}api/state"
echo
kill -TERM $SERVER                  # releases control and exits 0
wait $SERVER
