# Firmware parameters for configs/robots/crazyflie.yaml (27 g; gyro at 500 Hz).
THR_MDL_FAC: 1.0
IMU_GYRO_RATEMAX: 500
