# Firmware parameters for configs/robots/lmf.yaml. Slower motors (25 ms up) than the x500: softer rate loop.
THR_MDL_FAC: 1.0
IMU_GYRO_RATEMAX: 650
