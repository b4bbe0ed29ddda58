# Firmware parameters for configs/robots/x500.yaml (what differs from the defaults in the modules'
# *_params.h). THR_MDL_FAC must match the robot's thrust_curve_factor.
THR_MDL_FAC: 1.0
IMU_GYRO_RATEMAX: 650
