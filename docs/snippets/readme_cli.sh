djir --interface socketcan --channel can0 version
djir -i socketcan -c can0 move --yaw 30 --pitch -10 --time 2 --wait
djir -i socketcan -c can0 --json angles
