# docs/cli.md, "Logs": candump -l logs in and out (run against the emulator by the docs test).
cd "$(mktemp -d)"

# Record the bus as a candump -l log (canplayer replays it; Wireshark opens it).
djir --interface socketcan --channel can0 sniff --duration 1 --candump > session.log

# Decode it later: JSON lines that keep each line's timestamp ("ts"), or a table.
djir decode session.log
djir decode --table --stats session.log

# Every frame a command sends and receives, in the same format, on stderr.
djir --sim -v version 2> frames.log
djir decode --table frames.log
