export DJIR_INTERFACE=socketcan DJIR_CHANNEL=can0
djir recenter
djir selfie
djir follow yaw_follow                 # lock, yaw_follow or sport
djir orientation portrait_90           # landscape, landscape_180, portrait_90, portrait_minus_90, toggle, default
djir param get parameter_table follow_function motor_function
djir param set roll_mode=roll_360      # also parameter_table=1, motor_off=true
djir param set 0x14=0102               # any ID, raw hex value
djir param get 0x14 || echo "exit $?"  # any ID, raw; exit 1 if the gimbal does not return it
djir activetrack                       # toggles ActiveTrack
djir autotune                          # progress bar; keep the gimbal still
