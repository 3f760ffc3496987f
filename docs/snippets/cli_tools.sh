# Offline: build a packet from real units (the document's own sample, SEQ 0x1122).
djir frame position_control --yaw 3.2 --roll 4.8 --pitch 6.4 --time-for-action 2 --seq 0x1122

# The same as cansend lines, and a reply in the old-firmware layout.
djir frame position_control --yaw 3.2 --roll 4.8 --pitch 6.4 --time-for-action 2 --can
djir frame get_angles --reply --legacy --yaw 10 --data-type attitude

# Decode anything: a packet, candump logs, ID#DATA lines.
djir frame get_angles --query joint | djir decode -
djir frame camera_control --command start_recording --can | djir decode --stats -

# Listen to a live bus (never sends); --json prints what djir decode would.
djir --interface socketcan --channel can0 sniff --duration 1 --json
