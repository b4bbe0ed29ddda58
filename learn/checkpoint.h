// Training checkpoints: one binary file with the policy (actor, log-std, observation statistics) first,
// then the trainer state (critic, optimizer moments, value statistics, counters). Little-endian float32.
#pragma once
#include <string>
#include <vector>

#include "learn/dense_net.h"
#include "learn/mlp.h"
#include "learn/running_stats.h"

namespace nnfc::learn {

struct TrainerState {
  Mlp actor, critic;
  std::vector<float> log_std;
  RunningStats obs_stats, value_stats;
  bool normalize_obs = true;
  std::vector<float> actor_m, actor_v, critic_m, critic_v;
  long adam_steps = 0;
  float lr = 0;
  long iteration = 0, env_steps = 0;
};

void save_checkpoint(const std::string& path, const TrainerState& s);
// Throws std::runtime_error naming the file and the problem on bad input.
TrainerState load_checkpoint(const std::string& path);

// The deployable network: actor with (x - mean) / std folded into its first layer, output clipped.
DenseNet fold_observation_normalization(const Mlp& actor, const RunningStats& obs, bool normalize);
// Reads a checkpoint and returns its deployable policy.
DenseNet load_policy(const std::string& path);

}  // namespace nnfc::learn
