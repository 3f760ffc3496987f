#!/usr/bin/env bash
# With a token (djir serve --token T, or DJIR_SERVE_TOKEN=T): every call carries it.
set -eu
URL=${DJIR_URL:-http://127.0.0.1:8042/}
curl -sf -H "Authorization: Bearer $DJIR_SERVE_TOKEN" "${URL}api/state"
curl -s -o /dev/null -w '%{http_code}\n' "${URL}api/state"                 # 401 without it
