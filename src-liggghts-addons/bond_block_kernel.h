/* ----------------------------------------------------------------------
    Slaking DEM add-ons for LIGGGHTS 3.8.0, distributed under the terms of
    the GNU Public License, version 2 or later.

    A block of intact 3D bonds stepped lane by lane: the operations of
    pair_kinematics<3>, bond_step<3> on a bond inside its envelope,
    pair_forces<3> and, with ROLLS, rolling_step without damping, in their
    order, on structure-of-arrays inputs, with no branch per bond, so that
    the compiler runs the lanes in vector registers. The results are the
    scalar kernels' bit for bit (tests/unit/test_bond_block.cpp) when no
    multiply-add is fused (pair_gran_bonded.cpp: -ffp-contract=off). A block
    with a bond outside the envelope's fast test must be stepped through
    the scalar kernels instead (bond_block_step returns false). Pure: no
    LIGGGHTS includes, no side effects.
------------------------------------------------------------------------- */

#ifndef SLAKING_BOND_BLOCK_KERNEL_H
#define SLAKING_BOND_BLOCK_KERNEL_H

#include <cmath>

// The lanes' instruction set, AVX-512 F, CD, BW, DQ and VL (x86-64-v4), for the function
// that steps them (the target attribute), and whether this CPU has it. GCC only: it is
// where CMakeLists.txt keeps multiply-adds unfused for them (-ffp-contract=off); any
// other compiler has no lanes.
#if defined(__GNUC__) && !defined(__clang__) && !defined(__INTEL_COMPILER) && \
    defined(__x86_64__) && __GNUC__ >= 7
#define SLAKING_LANES_TARGET __attribute__((target("avx512f,avx512cd,avx512bw,avx512dq,avx512vl"), noinline))
#define SLAKING_LANES_COMPILED 1
#else
#define SLAKING_LANES_TARGET __attribute__((noinline))
#define SLAKING_LANES_COMPILED 0
#endif

namespace SlakingBond {

inline bool lanes_available()
{
#if SLAKING_LANES_COMPILED
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512cd") &&
         __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq") &&
         __builtin_cpu_supports("avx512vl");
#else
  return false;
#endif
}

// What the block's bonds share: one type pair's law, the shifted envelope,
// rolling (if any) with its default stiffness and no damping.
struct BlockLaw {
  double kn, kt;                   // N/m
  double tensile_strength;         // t_mu, N
  double shear_strength;           // c_mu, N
  double friction;                 // mu
  double gamma_n, gamma_t;         // per unit m* (or absolute: absolute_damping)
  bool absolute_damping;
  double rolling_width_ratio;      // b
  double rolling_kn;               // the rolling model's kn, for kn*w^2/16
  double dt;                       // the increment's time step, > 0
};

// A block of N bonds, i's side and j's, as pair_loop bonded reads them; the
// outputs overwrite nothing of the inputs.
template<int N>
struct BondBlock {
  // in: delta = x_i - x_j, radii, v_i - v_j, spins, masses, history
  double dx[N], dy[N], dz[N], radi[N], radj[N];
  double vrx[N], vry[N], vrz[N];
  double wix[N], wiy[N], wiz[N], wjx[N], wjy[N], wjz[N];
  double mi[N], mj[N];
  double ref_overlap[N], tensile_capacity[N];
  double shear_x[N], shear_y[N], shear_z[N];
  double moment_x[N], moment_y[N], moment_z[N];
  // out: force on i (j gets -force), torques, the new spring, Fn, moment
  double fx[N], fy[N], fz[N];
  double tix[N], tiy[N], tiz[N], tjx[N], tjy[N], tjz[N];
  double new_shear_x[N], new_shear_y[N], new_shear_z[N], fn_elastic[N];
  double new_moment_x[N], new_moment_y[N], new_moment_z[N];
};

// Steps all N bonds; false when any is outside the envelope's fast test
// (then the outputs are not a step: the caller takes the scalar kernels).
template<int N, bool ROLLS>
inline __attribute__((always_inline))
bool bond_block_step(const BlockLaw &law, BondBlock<N> &b)
{
  const double dt = law.dt, kn = law.kn, kt = law.kt, minus_kt = -law.kt;
  const double t_mu = law.tensile_strength, c_mu = law.shear_strength, mu = law.friction;
  const double gamma_n_law = law.gamma_n, gamma_t_law = law.gamma_t;
  const double width_ratio = law.rolling_width_ratio, rolling_kn = law.rolling_kn;
  // the loop's values are doubles and 64-bit masks only: a bool in it (this
  // flag, a reduction of bools) leaves GCC 12 without a vector type for it
  const double absolute_damping = law.absolute_damping ? 1. : 0.;
  long inside[N];  // the envelope's fast test, per bond
  for (int q = 0; q < N; q++) {
    // pair_kinematics<3>
    const double r = std::sqrt(b.dx[q]*b.dx[q] + b.dy[q]*b.dy[q] + b.dz[q]*b.dz[q]);
    const double rinv = 1./r;
    const double ex = b.dx[q]*rinv, ey = b.dy[q]*rinv, ez = b.dz[q]*rinv;
    const double overlap = b.radi[q] + b.radj[q] - r;
    const double cri = b.radi[q] - 0.5*overlap, crj = b.radj[q] - 0.5*overlap;
    const double vn = b.vrx[q]*ex + b.vry[q]*ey + b.vrz[q]*ez;
    const double wrx = (cri*b.wix[q] + crj*b.wjx[q])*rinv;
    const double wry = (cri*b.wiy[q] + crj*b.wjy[q])*rinv;
    const double wrz = (cri*b.wiz[q] + crj*b.wjz[q])*rinv;
    const double vtx = b.vrx[q] - vn*ex - (b.dz[q]*wry - b.dy[q]*wrz);
    const double vty = b.vry[q] - vn*ey - (b.dx[q]*wrz - b.dz[q]*wrx);
    const double vtz = b.vrz[q] - vn*ez - (b.dy[q]*wrx - b.dx[q]*wry);
    const double meff = b.mi[q]*b.mj[q]/(b.mi[q] + b.mj[q]);
    const double damping_mass = absolute_damping > 0. ? 1. : meff;
    const double gamma_n = damping_mass*gamma_n_law, gamma_t = damping_mass*gamma_t_law;
    // bond_step<3>: the spring advanced and turned into the tangent plane
    double sx = b.shear_x[q], sy = b.shear_y[q], sz = b.shear_z[q];
    sx += vtx*dt;
    sy += vty*dt;
    sz += vtz*dt;
    const double normal_part = sx*ex + sy*ey + sz*ez;
    sx -= normal_part*ex;
    sy -= normal_part*ey;
    sz -= normal_part*ez;
    const double fn_el = kn*(overlap - b.ref_overlap[q]);
    const double fn_damping = -gamma_n*vn;
    const double spring_sq = sx*sx + sy*sy + sz*sz;
    const double limit = c_mu + mu*(fn_el + t_mu);  // shear_limit, ENVELOPE_SHIFTED
    inside[q] = (fn_el >= -t_mu) & (limit >= 0.) & (kt*kt*spring_sq <= limit*limit);
    const double ftx = minus_kt*sx - gamma_t*vtx;
    const double fty = minus_kt*sy - gamma_t*vty;
    const double ftz = minus_kt*sz - gamma_t*vtz;
    // pair_forces<3>
    const double fn = fn_el + fn_damping;
    const double tor_x = ey*ftz - ez*fty, tor_y = ez*ftx - ex*ftz, tor_z = ex*fty - ey*ftx;
    b.fx[q] = fn*ex + ftx;
    b.fy[q] = fn*ey + fty;
    b.fz[q] = fn*ez + ftz;
    double tix = -cri*tor_x, tiy = -cri*tor_y, tiz = -cri*tor_z;
    double tjx = -crj*tor_x, tjy = -crj*tor_y, tjz = -crj*tor_z;
    b.new_shear_x[q] = sx; b.new_shear_y[q] = sy; b.new_shear_z[q] = sz;
    b.fn_elastic[q] = fn_el;
    if (ROLLS) {
      // rolling_friction bond/width on an intact bond (moment_step, rolling_step)
      const double fn_sum = fn_el + b.tensile_capacity[q];
      const double fn_eff = fn_sum < 0. ? 0. : fn_sum;          // std::max(fn_sum, 0.)
      const double di = 2.*b.radi[q], dj = 2.*b.radj[q];
      const double w = width_ratio*(2.*di*dj/(di + dj));
      const double k_roll = rolling_kn*w*w/16.;
      const double moment_limit = 0.5*w*fn_eff;
      const double mx0 = b.moment_x[q], my0 = b.moment_y[q], mz0 = b.moment_z[q];
      const double rx = b.wix[q] - b.wjx[q], ry = b.wiy[q] - b.wjy[q], rz = b.wiz[q] - b.wjz[q];
      const double mn = mx0*ex + my0*ey + mz0*ez;
      const double wn = rx*ex + ry*ey + rz*ez;
      const double rtx = rx - wn*ex, rty = ry - wn*ey, rtz = rz - wn*ez;
      const double kdt = k_roll*dt;
      double mx = mx0 - mn*ex + kdt*rtx;
      double my = my0 - mn*ey + kdt*rty;
      double mz = mz0 - mn*ez + kdt*rtz;
      const double mag_sq = mx*mx + my*my + mz*mz;
      const bool capped = mag_sq > moment_limit*moment_limit;
      const double scale = moment_limit/std::sqrt(mag_sq);
      mx = capped ? mx*scale : mx;
      my = capped ? my*scale : my;
      mz = capped ? mz*scale : mz;
      b.new_moment_x[q] = mx; b.new_moment_y[q] = my; b.new_moment_z[q] = mz;
      tix -= mx; tiy -= my; tiz -= mz;
      tjx += mx; tjy += my; tjz += mz;
    }
    b.tix[q] = tix; b.tiy[q] = tiy; b.tiz[q] = tiz;
    b.tjx[q] = tjx; b.tjy[q] = tjy; b.tjz[q] = tjz;
  }
  long all_inside = 1;
  for (int q = 0; q < N; q++) all_inside &= inside[q];
  return all_inside != 0;
}

}  // namespace SlakingBond

#endif
