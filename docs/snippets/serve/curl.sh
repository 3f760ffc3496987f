#!/usr/bin/env bash
# The REST API with curl. DJIR_URL: where djir serve listens (its first line of output).
set -eu
URL=${DJIR_URL:-http://127.0.0.1:8042/}
JSON='Content-Type: application/json'

curl -sf "${URL}api/state"                                            # attitude, joint, mode, owner...
curl -sf -X POST "${URL}api/move" -H "$JSON" -d '{"yaw": 30, "pitch": -10, "time": 2}'
sleep 2                                      # a move is acknowledged at once and takes "time" s
curl -sf -X POST "${URL}api/move" -H "$JSON" -d '{"yaw": 15, "relative": true, "time": 1}'
sleep 1.2
curl -sf -X POST "${URL}api/presets" -H "$JSON" -d '{"name": "door"}'        # save the attitude
curl -sf -X POST "${URL}api/recenter" -H "$JSON" -d '{}'
curl -sf -X POST "${URL}api/presets/door/goto" -H "$JSON" -d '{"time": 2}'
curl -sf -X POST "${URL}api/camera" -H "$JSON" -d '{"action": "shutter"}'
curl -sf -X POST "${URL}api/focus" -H "$JSON" -d '{"position": 2048}'
curl -sf "${URL}api/presets"

# Out of range: 422 naming the field and the allowed range; nothing is sent to the gimbal.
curl -s -X POST "${URL}api/move" -H "$JSON" -d '{"pitch": 170}'
