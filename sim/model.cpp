#include "sim/model.h"

namespace sim {

// linear lookups: models have tens of bodies and this is never on a hot path
int Model::body_id(const std::string& n) const {
  for (int i = 0; i < nbody; ++i)
    if (body_name[i] == n) return i;
  return -1;
}

int Model::joint_id(const std::string& n) const {
  for (int j = 0; j < njnt; ++j)
    if (jnt_name[j] == n) return j;
  return -1;
}

}  // namespace sim
