// Cold-start initialisation for pose fitting: a pose close to the measured joints, computed
// directly (no iterations), from which Levenberg–Marquardt converges.
//
//  1. Scale: Σ measured bone lengths / Σ model bone lengths over bones whose two ends are measured
//     (else over measured joints and their nearest measured ancestor); the model's scale if none.
//  2. Base: a weighted Kabsch fit of the home positions of the joints rigidly attached to the base
//     (the base, its children, and joints reached only through DoF-free joints) to their
//     measurements. If those home points are collinear (fish, mouse: only the first bone), the
//     direction comes from the farthest measured pair and the roll from the plane of all measured
//     joints: the home z axis goes to that plane's normal (the bending joints' yaw axis), signed
//     toward `up` (default +z, toward the camera in camera coordinates with z < 0 in front).
//  3. Every other joint, parents first: the rotation within its DoF mask that best points its
//     children (or, for an unmeasured child, the first measured joint below it) at their
//     measurements: closed form for a single axis, smallest rotation / Kabsch projected onto the
//     mask otherwise. Translational DoF start at zero.
// No allocation after construction.
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <span>

#include <Eigen/Core>

#include "liex/kinematics/forward_kinematics.hpp"
#include "liex/kinematics/kabsch.hpp"
#include "liex/kinematics/kinematic_model.hpp"
#include "liex/kinematics/pose.hpp"
#include "liex/linalg/symmetric_eigen.hpp"

namespace liex {

template <KinematicModel M>
class PoseInitializer {
 public:
  using S = typename M::Scalar;
  using Vector3 = typename M::Vector3;
  using Params = typename M::Params;
  using Matrix3 = Eigen::Matrix<S, 3, 3>;

  explicit PoseInitializer(const M& model)
      : model_(model),
        home1_(make_joint_array<Vector3>(model, Vector3::Zero())),
        rigid_(make_joint_array<char>(model, char(0))),
        child_begin_(make_joint_array<int>(model, 0)),
        children_(make_joint_array<int>(model, -1)),
        nearest_(make_joint_array<int>(model, -1)),
        frames_(make_joint_array<SE3<S>>(model)) {
    const int n = model.num_joints();
    // Scale-1 home positions (the model's own scale divided out).
    for (int j = 1; j < n; ++j) home1_[idx(j)] = home1_[idx(model.parent(j))] + model.offset(j);
    // Joints rigidly attached to the base.
    rigid_[0] = 1;
    for (int j = 1; j < n; ++j) {
      const int p = model.parent(j);
      rigid_[idx(j)] = char((p == 0 || (rigid_[idx(p)] && model.dof(p).empty())) && !model.dof(j).has_translation());
    }
    // Children lists (CSR): child_begin_[j] .. child_begin_[j+1]-1 (the last joint's end is n - 1).
    int count = 0;
    for (int j = 0; j < n; ++j) {
      child_begin_[idx(j)] = count;
      for (int c = j + 1; c < n; ++c)
        if (model.parent(c) == j) children_[idx(count++)] = c;
    }
  }

  /// Fills `params` and `scale` with the initial pose for `measured` (NaN rows = missing) with
  /// weights `w` (w[k] = 0 for missing joints). `scale_hint`: NaN → estimate (fit_scale) or use the
  /// model's scale; otherwise used as is.
  void initialise(std::span<const Vector3> measured, std::span<const S> w, bool estimate_scale, S scale_hint,
                  const Vector3& up, Params& params, S& scale) {
    const int n = model_.num_joints();
    auto ok = [&](int k) { return w[idx(k)] > S(0); };

    // 1. Scale.
    if (!std::isnan(static_cast<double>(scale_hint))) {
      scale = scale_hint;
    } else if (!estimate_scale) {
      scale = model_.scale();
    } else {
      scale = estimate_scale_from(measured, ok);
    }

    // Nearest measured joint in each subtree (children have larger indices: one reverse pass).
    for (int k = n - 1; k >= 0; --k) {
      nearest_[idx(k)] = ok(k) ? k : -1;
      if (nearest_[idx(k)] >= 0) continue;
      for (int c : children(k))
        if (nearest_[idx(c)] >= 0) {
          nearest_[idx(k)] = nearest_[idx(c)];
          break;
        }
    }

    params.setZero();
    // 2. Base.
    if (model_.dof(0) == dof::full) {
      const SE3<S> base = initial_base(measured, ok, scale, up);
      set_joint_twist(model_, params, 0, base.log());
      frames_[0] = kinematics_detail::local_transform(model_, params, 0, scale);
    } else {
      orient_joint(0, SE3<S>(), measured, w, scale, params);
    }
    // 3. The other joints, parents first.
    for (int j = 1; j < n; ++j) {
      SE3<S> pre = frames_[idx(model_.parent(j))];
      pre.translation() += pre.so3() * (scale * model_.offset(j));
      orient_joint(j, pre, measured, w, scale, params);
    }
  }

 private:
  static std::size_t idx(int j) { return static_cast<std::size_t>(j); }

  struct ChildRange {
    const int* b;
    const int* e;
    const int* begin() const { return b; }
    const int* end() const { return e; }
  };
  ChildRange children(int j) const {
    const int n = model_.num_joints();
    const int b = child_begin_[idx(j)];
    const int e = j + 1 < n ? child_begin_[idx(j + 1)] : n - 1;
    return {children_.data() + b, children_.data() + e};
  }

  template <class Ok>
  S estimate_scale_from(std::span<const Vector3> m, Ok ok) const {
    double num = 0.0, den = 0.0;
    for (int k = 1; k < model_.num_joints(); ++k) {
      const int p = model_.parent(k);
      if (ok(k) && ok(p)) {
        num += static_cast<double>((m[idx(k)] - m[idx(p)]).norm());
        den += static_cast<double>(model_.offset(k).norm());
      }
    }
    if (!(den > 0.0)) {
      for (int k = 1; k < model_.num_joints(); ++k) {
        if (!ok(k)) continue;
        int a = model_.parent(k);
        while (a >= 0 && !ok(a)) a = model_.parent(a);
        if (a < 0) continue;
        num += static_cast<double>((m[idx(k)] - m[idx(a)]).norm());
        den += static_cast<double>((home1_[idx(k)] - home1_[idx(a)]).norm());
      }
    }
    if (den > 0.0 && num > 0.0) return static_cast<S>(num / den);
    return model_.scale();
  }

  template <class Ok>
  SE3<S> initial_base(std::span<const Vector3> m, Ok ok, S scale, const Vector3& up) const {
    const int n = model_.num_joints();
    RigidAlignment<S> align;
    for (int k = 0; k < n; ++k)
      if (rigid_[idx(k)] && ok(k)) align.add(scale * home1_[idx(k)], m[idx(k)]);
    if (align.well_posed()) return align.solve();

    // Direction from the farthest-apart measured pair (rigid group first, else any joints).
    int a = -1, b = -1;
    S best = S(0);
    for (int pass = 0; pass < 2 && a < 0; ++pass) {
      for (int i = 0; i < n; ++i) {
        if (!ok(i) || (pass == 0 && !rigid_[idx(i)])) continue;
        for (int k = i + 1; k < n; ++k) {
          if (!ok(k) || (pass == 0 && !rigid_[idx(k)])) continue;
          const S dh = (home1_[idx(k)] - home1_[idx(i)]).norm();
          if (dh > best && (m[idx(k)] - m[idx(i)]).norm() > S(0)) {
            best = dh;
            a = i;
            b = k;
          }
        }
      }
    }
    Vector3 up_n = up.norm() > S(0) ? Vector3(up.normalized()) : Vector3::UnitZ();
    if (a < 0) {  // a single measured joint: place it, z toward `up`
      int only = 0;
      while (only < n && !ok(only)) ++only;
      const Matrix3 r = rotation_between<S>(Vector3::UnitZ(), up_n);
      const Vector3 t = only < n ? Vector3(m[idx(only)] - r * (scale * home1_[idx(only)])) : Vector3::Zero();
      return SE3<S>(SO3<S>::from_matrix(r), t);
    }
    const Vector3 ah = (home1_[idx(b)] - home1_[idx(a)]).normalized();
    const Vector3 dw = (m[idx(b)] - m[idx(a)]).normalized();
    // Roll: the plane of all measured joints, if they span one.
    Vector3 nw = plane_normal(m, ok).value_or(up_n);
    if (nw.dot(up_n) < S(0)) nw = -nw;
    const Matrix3 rw = frame_from(dw, nw);
    const Matrix3 rh = frame_from(ah, Vector3::UnitZ());
    const Matrix3 r = rw * rh.transpose();
    return SE3<S>(SO3<S>::from_matrix(r), m[idx(a)] - r * (scale * home1_[idx(a)]));
  }

  // Orthonormal frame [y, z', y × z'] with first axis `y` (unit) and second the part of `z` ⟂ y.
  static Matrix3 frame_from(const Vector3& y, const Vector3& z) {
    Vector3 zp = z - z.dot(y) * y;
    if (zp.norm() < S(1e-6)) {
      zp = Vector3::UnitX() - y.x() * y;
      if (zp.norm() < S(1e-6)) zp = Vector3::UnitY() - y.y() * y;
    }
    zp.normalize();
    Matrix3 f;
    f.col(0) = y;
    f.col(1) = zp;
    f.col(2) = y.cross(zp);
    return f;
  }

  template <class Ok>
  std::optional<Vector3> plane_normal(std::span<const Vector3> m, Ok ok) const {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    int cnt = 0;
    for (int k = 0; k < model_.num_joints(); ++k)
      if (ok(k)) {
        mean += m[idx(k)].template cast<double>();
        ++cnt;
      }
    if (cnt < 3) return std::nullopt;
    mean /= cnt;
    Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
    for (int k = 0; k < model_.num_joints(); ++k)
      if (ok(k)) {
        const Eigen::Vector3d d = m[idx(k)].template cast<double>() - mean;
        c += d * d.transpose();
      }
    const auto es = symmetric_eigen<double, 3>(c);
    const Eigen::Vector3d e = es.values;
    if (!(e(2) > 0.0) || e(1) < 1e-6 * e(2)) return std::nullopt;  // collinear: no plane
    return Vector3(es.vectors.col(0).cast<S>());
  }

  // Sets joint j's parameters (pre = its frame before its own motion) and its frame.
  void orient_joint(int j, const SE3<S>& pre, std::span<const Vector3> m, std::span<const S> w, S scale,
                    Params& params) {
    const DofMask mask = model_.dof(j);
    auto slice = params.segment(model_.dof_start(j), mask.count());
    if (mask.has_rotation()) {
      const SO3<S> rinv = pre.so3().inverse();
      Matrix3 h = Matrix3::Zero();
      Vector3 o_sum = Vector3::Zero(), d_sum = Vector3::Zero();
      int pairs = 0;
      for (int c : children(j)) {
        const int t = nearest_[idx(c)];
        if (t < 0) continue;
        const Vector3 o = scale * (home1_[idx(t)] - home1_[idx(j)]);
        const Vector3 d = rinv * Vector3(m[idx(t)] - pre.translation());
        if (o.norm() <= S(0) || d.norm() <= S(0)) continue;
        h += w[idx(t)] * o * d.transpose();
        o_sum += w[idx(t)] * o;
        d_sum += w[idx(t)] * d;
        ++pairs;
      }
      if (pairs > 0) {
        const DofMask rot = mask.rotation_part();
        Vector3 omega = Vector3::Zero();
        if (rot.count() == 1) {
          // Best angle about the single axis a: maximise Σ w d·R_a(θ) o.
          const int c = rot.component_at(0);
          const Vector3 a = Vector3::Unit(c);
          const Matrix3 ha = h;  // Σ w o dᵀ
          // Σ w o⊥·d⊥ = tr(P H) with P = I − a aᵀ; Σ w a·(o × d) = vee of the antisymmetric part.
          const S cos_term = ha.trace() - a.dot(ha * a);
          const S sin_term = a.x() * (ha(1, 2) - ha(2, 1)) + a.y() * (ha(2, 0) - ha(0, 2)) + a.z() * (ha(0, 1) - ha(1, 0));
          omega(c) = std::atan2(sin_term, cos_term);
        } else {
          Matrix3 r;
          if (pairs >= 2) {
            const Vector3 e = symmetric_eigen<S, 3>(Matrix3(h * h.transpose())).values;
            r = e(1) > S(1e-12) * e(2) ? kabsch_rotation<S>(h) : rotation_between<S>(o_sum, d_sum);
          } else {
            r = rotation_between<S>(o_sum, d_sum);
          }
          const Vector3 full = SO3<S>::from_matrix(r).log();
          for (int c : rot.components()) omega(c) = full(c);
        }
        Twist<S> xi = Twist<S>::Zero();
        xi.template head<3>() = omega;
        compress_twist<S>(mask, xi, slice);
      }
    }
    frames_[idx(j)] = pre * kinematics_detail::joint_motion<S>(mask, slice);
  }

  M model_;
  JointArray<M, Vector3> home1_;
  JointArray<M, char> rigid_;
  JointArray<M, int> child_begin_;
  JointArray<M, int> children_;
  JointArray<M, int> nearest_;
  JointArray<M, SE3<S>> frames_;
};

}  // namespace liex
