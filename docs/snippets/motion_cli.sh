export DJIR_INTERFACE=socketcan DJIR_CHANNEL=can0
djir run examples/motion/reveal.json --dry-run --plot reveal.svg   # check, print the plan, draw it; no gimbal
djir run examples/motion/pan.json --plot pan.svg      # move (progress bar; Ctrl-C stops and releases)
djir preset save wide --pose yaw=-90,pitch=0          # or without --pose: the attitude now
djir preset goto wide --time 1 --wait
djir preset list
djir timelapse --start yaw=-10,pitch=0 --end yaw=10,pitch=-5 --shots 3 --interval 0.5 --settle 0.2
djir pano --rows 2 --cols 2 --fov 60x40 --overlap 0.3 --settle 0.2 --speed 90
djir record take.json --for 1 --rate 20                # move it by hand or joystick meanwhile
djir replay take.json
rm -f pan.svg reveal.svg take.json
