# The paper's square test mission (CONVENTIONS.md; module firmware/modules/setpoint_square). These are
# firmware parameters: `nnfc fly --mission configs/missions/square.yaml` applies them after the robot's.
NN_TEST_DIST: 0.7   # m, half side (a 1.4 m square)
NN_TEST_TIME: 5.0   # s per setpoint; the mission is done after 6 x this
NN_TEST_CLK: 1      # corner order (d,d) (d,-d) (-d,-d) (-d,d); 0 reverses it
NN_TEST_ALT: 1.0    # m
