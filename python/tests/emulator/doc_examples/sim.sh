#!/bin/sh
# docs/emulator.md: djir sim from a shell (run by test_doc_examples.py).
set -e
djir sim --pty --duration 2 > sim.log &
sleep 1
pty=$(head -n 1 sim.log)
python3 -c "import can; can.Bus(interface='slcan', channel='$pty', sleep_after_open=0).shutdown()"
wait
grep -q 'slcan: channel opened' sim.log
