# Firmware tuning for configs/robots/x500.yaml: what differs from the defaults in the modules' *_params.h
# (NAME: value). The vehicle's own parameters (THR_MDL_FAC from motor_model.thrust_curve_factor,
# IMU_GYRO_RATEMAX from gyro.rate_hz) come from the robot file; setting one here to another value is an error.
# None needed: the defaults fly this vehicle.
