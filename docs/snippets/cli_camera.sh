export DJIR_INTERFACE=socketcan DJIR_CHANNEL=can0
djir camera shutter
djir camera record-start
djir camera status
djir camera record-stop
djir focus calibrate auto --wait       # returns when the calibration is over
djir focus set 2048
djir focus get
djir push listen --count 3             # enable the 0E/08 push, print three, disable
djir watch --duration 2                # live view; without --duration, Ctrl-C ends it
