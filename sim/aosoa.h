// AoSoA blocks of envs: a block is one State<Lane> / Params<Lane> (every field a Lane: [field][lane]),
// and N envs are ceil(N / W) blocks ([block][field][lane], Box2D v3's b2FloatW layout). These helpers
// move one env between its scalar float form and its lane of a block.
#pragma once
#include <cstddef>

#include "sim/lane.h"
#include "sim/state.h"

namespace sim {

// blocks for n envs (the last one padded)
inline int block_count(int n) { return (n + kLaneWidth - 1) / kLaneWidth; }

// lane `lane` of the block <- the scalar env (q, v, impulse)
inline void set_lane(State<Lane>& block, int lane, const State<float>& s) {
  for (std::size_t k = 0; k < block.q.size(); ++k) block.q[k].set(lane, s.q[k]);
  for (std::size_t k = 0; k < block.v.size(); ++k) block.v[k].set(lane, s.v[k]);
  for (std::size_t k = 0; k < block.impulse.size(); ++k) block.impulse[k].set(lane, s.impulse[k]);
}

// the scalar env <- lane `lane` of the block
inline void get_lane(const State<Lane>& block, int lane, State<float>& s) {
  for (std::size_t k = 0; k < block.q.size(); ++k) s.q[k] = block.q[k][lane];
  for (std::size_t k = 0; k < block.v.size(); ++k) s.v[k] = block.v[k][lane];
  for (std::size_t k = 0; k < block.impulse.size(); ++k) s.impulse[k] = block.impulse[k][lane];
}

inline void set_lane(Params<Lane>& block, int lane, const Params<float>& p) {
  block.mu.set(lane, p.mu);
  block.added_base_mass.set(lane, p.added_base_mass);
  block.kp.set(lane, p.kp);
  block.kd.set(lane, p.kd);
}

inline void get_lane(const Params<Lane>& block, int lane, Params<float>& p) {
  p.mu = block.mu[lane];
  p.added_base_mass = block.added_base_mass[lane];
  p.kp = block.kp[lane];
  p.kd = block.kd[lane];
}

// lane `lane` of a contact slot <- the scalar slot (every field, the inactive ones too)
inline void set_lane(Contact<Lane>& block, int lane, const Contact<float>& c) {
  block.p.x.set(lane, c.p.x), block.p.y.set(lane, c.p.y), block.p.z.set(lane, c.p.z);
  block.n.x.set(lane, c.n.x), block.n.y.set(lane, c.n.y), block.n.z.set(lane, c.n.z);
  block.depth.set(lane, c.depth);
  block.body.set(lane, c.body);
  block.geom.set(lane, c.geom);
  block.active.set(lane, c.active);
}

inline void get_lane(const Contact<Lane>& block, int lane, Contact<float>& c) {
  c.p = {block.p.x[lane], block.p.y[lane], block.p.z[lane]};
  c.n = {block.n.x[lane], block.n.y[lane], block.n.z[lane]};
  c.depth = block.depth[lane];
  c.body = block.body[lane];
  c.geom = block.geom[lane];
  c.active = block.active[lane];
}

// lane `lane` of a pose <- the scalar pose, and back
inline void get_lane(const Pose<Lane>& block, int lane, Pose<float>& x) {
  for (int i = 0; i < 9; ++i) x.R.m[i] = block.R.m[i][lane];
  x.p = {block.p.x[lane], block.p.y[lane], block.p.z[lane]};
}

}  // namespace sim
