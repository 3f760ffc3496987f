# No hardware: the built-in emulator, in-process.
djir --sim version

# A SocketCAN adapter (candleLight/gs_usb, PEAK, Kvaser, ... once `ip link` brought it up).
djir --interface socketcan --channel can0 version

# A CANable-style serial adapter with slcan firmware.
djir --interface slcan --channel /dev/ttyACM0 version

# Once per shell instead of on every command.
export DJIR_INTERFACE=socketcan DJIR_CHANNEL=can0
djir version
djir angles --json
unset DJIR_INTERFACE DJIR_CHANNEL

# Every frame on stderr, machine-readable result on stdout.
djir --sim -v --json angles --attitude
