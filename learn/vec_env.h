// The interface PPO trains against: N environments stepped together, observations and actions stored
// column-major (one environment per column). Finished environments reset themselves inside step().
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace nnfc::learn {

class VecEnv {
 public:
  virtual ~VecEnv() = default;
  virtual int num_envs() const = 0;
  virtual int obs_size() const = 0;
  virtual int action_size() const = 0;
  // Resets every environment; obs: obs_size x num_envs.
  virtual void reset(std::uint64_t seed, float* obs) = 0;
  // actions: action_size x num_envs (raw policy samples; the env clips). Writes the next observation
  // (the first of a new episode where one ended), reward, done (episode ended) and timeout (ended by
  // the time limit rather than a failure; implies done).
  virtual void step(const float* actions, float* obs, float* reward, std::uint8_t* done, std::uint8_t* timeout) = 0;
  // Task-specific statistics of episodes finished since the last call, e.g. {"success", 0.97}.
  virtual std::vector<std::pair<std::string, double>> take_episode_stats() { return {}; }
};

}  // namespace nnfc::learn
