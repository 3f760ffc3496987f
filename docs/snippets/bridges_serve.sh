# The djir serve / djir gamepad command lines of docs/visca.md, osc.md, freed.md and
# gamepad.md. Each server is started for 2 s and stopped with Ctrl-C (SIGINT), as a user
# would; it must come up and stop without an error. The HTTP dashboard goes to a free port
# so parallel runs do not collide (the docs leave it at its default, 127.0.0.1:8042).
djir() {
  local rc=0 args=("$@")
  if [ "$1" = serve ] && [[ " $* " != *" --http "* ]]; then args+=(--http 127.0.0.1:0); fi
  timeout -s INT 2 "$(type -P djir)" "${args[@]}" >/dev/null || rc=$?
  if [ "$rc" != 0 ] && [ "$rc" != 124 ]; then echo "djir $* exited $rc" >&2; return "$rc"; fi
}

# visca.md
djir serve -i slcan -c /dev/ttyACM0 --visca 127.0.0.1:52381
djir serve --sim --visca 127.0.0.1:52381 --visca-max-speed 60 --visca-drive-timeout 2

# osc.md
djir serve -i slcan -c /dev/ttyACM0 --osc 127.0.0.1:9000 --osc-reply 127.0.0.1:9001 --osc-rate 20

# freed.md
djir serve -i slcan -c /dev/ttyACM0 --freed 127.0.0.1:40000 --freed-camera-id 1 --freed-rate 50

# all bridges on one gimbal
djir serve -i slcan -c /dev/ttyACM0 --visca 127.0.0.1:52381 --osc 127.0.0.1:9000 --freed 127.0.0.1:40000

# gamepad.md (no pad on this machine: the command must say so and exit 1)
if ! ls /dev/input/event* >/dev/null 2>&1; then
  rc=0; command djir gamepad --sim 2>/dev/null || rc=$?; [ "$rc" = 1 ]
fi
djir gamepad --list
