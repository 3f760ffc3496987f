# Exit 2: a value out of range (nothing is sent; the adapter is not even opened).
djir --sim move --yaw 200 || echo "exit $?"

# Exit 3: the adapter is missing; exit 4: nothing answers.
djir --interface slcan --channel /dev/ttyUSB9 version || echo "exit $?"
djir --interface virtual --channel nobody --timeout 0.2 version || echo "exit $?"
