export DJIR_INTERFACE=socketcan DJIR_CHANNEL=can0
djir joystick --yaw 0.5 --for 2        # half deflection for 2 s, then centred
djir dial -0.25 --for 1                # the dial input, turned a quarter
djir version --device remote_controller
djir announce 01.00.00.00 --count 3    # the v2.5 host announcement, once a second
