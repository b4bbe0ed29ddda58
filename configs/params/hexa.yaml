# Firmware parameters for configs/robots/hexa.yaml (gyro at 500 Hz).
THR_MDL_FAC: 0.5
IMU_GYRO_RATEMAX: 500
