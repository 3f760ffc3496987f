#!/usr/bin/env bash
# Run a keyframe sequence (the format of docs/motion.md), watch it, stop it.
set -eu
URL=${DJIR_URL:-http://127.0.0.1:8042/}
JSON='Content-Type: application/json'
curl -sf -X POST "${URL}api/sequences/run" -H "$JSON" \
  -d '{"keyframes": [{"t": 0, "yaw": 0}, {"t": 4, "yaw": 60, "ease": "in-out"}, {"t": 8, "yaw": 0}]}'
sleep 1
curl -sf "${URL}api/sequences/status"
curl -sf -X POST "${URL}api/sequences/stop" -H "$JSON" -d '{}'     # zero speed, release
