export DJIR_INTERFACE=socketcan DJIR_CHANNEL=can0
djir angles
djir move --yaw 45 --time 2 --wait            # absolute; roll and pitch stay where they are
djir move --pitch -15 --relative --time 1     # relative to where it is now
djir speed --yaw 30 --for 2                   # 30 °/s for 2 s, then stop and release
djir limits get
djir limits set --yaw-max 90 --yaw-min 90     # the others keep their values
djir stiffness set --pitch 60
djir --json stiffness get
