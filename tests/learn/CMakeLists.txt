nnfc_gtest(test_learn
  SOURCES test_mlp.cpp test_ppo.cpp test_checkpoint.cpp
  LIBS nnfc_learn)
