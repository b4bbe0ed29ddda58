# A figure-eight (Lissajous: x = 1.5 sin(wt), y = 0.75 sin(2wt), one loop in 6.7 s: up to 2.0 m/s) at 1 m,
# flown by `nnfc fly --mission configs/missions/figure8.yaml`. Firmware parameters of setpoint_square:
# hold (0, 0, -1) for NN_TEST_TIME, NN_F8_LOOPS loops, hold again; setpoints at 50 Hz with velocity and
# acceleration feed-forward (the cascade uses them; a policy sees the position only).
NN_TEST_SHAPE: 1
NN_TEST_TIME: 5.0
NN_TEST_ALT: 1.0
NN_F8_X: 1.5
NN_F8_Y: 0.75
NN_F8_PERIOD: 6.7
NN_F8_LOOPS: 2
