#pragma once
// The MuJoCo twins' one way of applying a contact law: a site's world velocity from its Jacobian
// (mj_jacSite, rows x and z of the planar model), and a world force there as qfrc += Jᵀ f.
#include <mujoco/mujoco.h>

#include <vector>

#include "core/planar.hpp"

namespace bipedsim::walk_bench {

/// World velocity (x, z) of `site`; its 3 x nv Jacobian is left in `jacobian`.
inline Vec2 site_velocity(const mjModel* m, const mjData* d, int site,
                          std::vector<double>& jacobian) {
  mj_jacSite(m, d, jacobian.data(), nullptr, site);
  double vx = 0.0, vz = 0.0;
  for (int k = 0; k < m->nv; ++k) {
    vx += jacobian[k] * d->qvel[k];
    vz += jacobian[2 * m->nv + k] * d->qvel[k];
  }
  return {vx, vz};
}

/// Adds the world force (fx, fz) at the site whose Jacobian site_velocity left in `jacobian`.
inline void apply_site_force(const mjModel* m, mjData* d, const std::vector<double>& jacobian,
                             double fx_N, double fz_N) {
  for (int k = 0; k < m->nv; ++k)
    d->qfrc_applied[k] += jacobian[k] * fx_N + jacobian[2 * m->nv + k] * fz_N;
}

}  // namespace bipedsim::walk_bench
