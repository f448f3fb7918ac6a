// Reference timings for Jacobian Lab's `benches/kinematics.rs`: Pinocchio's Jacobians and
// Eigen's SVDs on the same UR5 and Franka Panda kinematic models as jaclab's built-ins
// (`src/robots/builtin.rs`), at the same poses. Built and run by `run.sh` (see README.md).
//
// Compile-time switches (run.sh builds this file up to three ways):
//   PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION  defined: the Pinocchio algorithms that the wheel
//       instantiates (computeJointJacobians, getJointJacobian, forwardKinematics for the
//       default double model) are called in libpinocchio_default.so, as cmeel built it
//       (baseline x86-64, GCC 14); labels become `reference/pinocchio-lib/...`. Undefined (the
//       default): header-only, everything is compiled here with this file's flags.
//   REF_LABEL_SUFFIX  a string appended to every label, e.g. "/march-native".
// Command line:
//   (none)              all measurements
//   --pinocchio-only    the Pinocchio measurements only
//   --sanity FILE       no timing: writes the poses' tool transforms, spatial and geometric
//                       Jacobians and singular values to FILE as JSON (compare.py checks them
//                       against `jaclab`) and prints the tool positions.
//
// Timing: std::chrono::steady_clock; a warm-up, then REPS = 31 repetitions of a batch of calls
// (the batch is sized to ~20 ms); the median ns per call is printed and, as a comment, the
// fastest repetition's. The input (q or J) is laundered through an empty asm with a "memory"
// clobber before every call and the output's address after it, so the compiler can neither
// hoist the call out of the loop nor drop it (criterion's `black_box` on a constant input).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SVD>

#include "pinocchio/multibody.hpp"
#include "pinocchio/algorithm/frames.hpp"
#include "pinocchio/algorithm/jacobian.hpp"
#include "pinocchio/algorithm/kinematics.hpp"

#ifndef REF_LABEL_SUFFIX
#define REF_LABEL_SUFFIX ""
#endif

#ifdef PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION
static const char *const PIN_LABEL = "pinocchio-lib";
#else
static const char *const PIN_LABEL = "pinocchio";
#endif

using pinocchio::Data;
using pinocchio::Model;
using pinocchio::SE3;

// ---------------------------------------------------------------------------------------------
// Optimisation barriers.

// The compiler must assume *p was read and anything reachable may have been written.
static inline void escape(const void *p) { asm volatile("" : : "g"(p) : "memory"); }

// ---------------------------------------------------------------------------------------------
// The timing loop.

static const int REPS = 31;

struct Timing
{
    double median_ns, min_ns;
};

template <class F>
static Timing ns_per_call(F &&f, long batch)
{
    using clock = std::chrono::steady_clock;
    // Warm-up: at least ~50 ms or one batch, whichever is longer.
    {
        const auto t0 = clock::now();
        long n = 0;
        while (n < batch || clock::now() - t0 < std::chrono::milliseconds(50))
        {
            for (int k = 0; k < 1000; ++k) f();
            n += 1000;
        }
    }
    std::vector<double> per_call(REPS);
    for (int r = 0; r < REPS; ++r)
    {
        const auto t0 = clock::now();
        for (long i = 0; i < batch; ++i) f();
        const auto t1 = clock::now();
        per_call[r] = std::chrono::duration<double, std::nano>(t1 - t0).count() / double(batch);
    }
    std::sort(per_call.begin(), per_call.end());
    return {per_call[REPS / 2], per_call[0]};
}

// Picks a batch size so one repetition lasts about `target_ms` (at least 1000 calls).
template <class F>
static long calibrate(F &&f, double target_ms)
{
    using clock = std::chrono::steady_clock;
    long n = 1000;
    for (;;)
    {
        const auto t0 = clock::now();
        for (long i = 0; i < n; ++i) f();
        const double ms = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
        if (ms > target_ms / 4.0 || n > (1L << 26))
            return std::max(1000L, long(double(n) * target_ms / std::max(ms, 1e-3)));
        n *= 4;
    }
}

template <class F>
static void report(const std::string &id, F &&f)
{
    const long batch = calibrate(f, 20.0); // 31 x 20 ms ~ 0.6 s per line
    const Timing t = ns_per_call(f, batch);
    // "<id>  <median> ns", then a comment: the fastest repetition and the batch size.
    std::printf("%-62s %9.1f ns   # min %.1f ns, median of %d x %ld calls\n", (id + REF_LABEL_SUFFIX).c_str(),
                t.median_ns, t.min_ns, REPS, batch);
    std::fflush(stdout);
}

// ---------------------------------------------------------------------------------------------
// Elementary transforms.

static SE3 Tx(double a) { return SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(a, 0, 0)); }
static SE3 Tz(double d) { return SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, d)); }
static SE3 Rx(double alpha)
{
    // Exactly cos/sin, as a DH implementation would compute them (cos(pi/2) = 6.1e-17, not 0).
    const double c = std::cos(alpha), s = std::sin(alpha);
    Eigen::Matrix3d R;
    R << 1, 0, 0, 0, c, -s, 0, s, c;
    return SE3(R, Eigen::Vector3d::Zero());
}

struct Robot
{
    Model model;
    SE3 tool;                 // flange placement in the last joint's frame
    pinocchio::JointIndex last = 0;
};

// UR5, standard DH: T_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i), rows (a, alpha, d) below.
// As a Pinocchio chain of revolute-z joints: joint 1 at the base (identity placement), joint i+1
// placed at Tz(d_i) Tx(a_i) Rx(alpha_i) in joint i's frame, and the flange at
// Tz(d_6) Tx(a_6) Rx(alpha_6) in joint 6's frame. Then oMi(6) * tool = prod_i T_i.
static Robot make_ur5()
{
    const double h = M_PI / 2;
    const double rows[6][3] = {
        {0.0, h, 0.089159}, {-0.425, 0.0, 0.0}, {-0.39225, 0.0, 0.0},
        {0.0, h, 0.10915},  {0.0, -h, 0.09465}, {0.0, 0.0, 0.0823},
    };
    const char *names[6] = {"shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3"};
    Robot r;
    pinocchio::JointIndex parent = 0;
    SE3 placement = SE3::Identity();
    for (int i = 0; i < 6; ++i)
    {
        parent = r.model.addJoint(parent, pinocchio::JointModelRZ(), placement, names[i]);
        const double a = rows[i][0], alpha = rows[i][1], d = rows[i][2];
        placement = Tz(d) * Tx(a) * Rx(alpha);
    }
    r.last = parent;
    r.tool = placement;
    r.model.addFrame(pinocchio::Frame("tool", parent, r.tool, pinocchio::OP_FRAME));
    return r;
}

// Panda, modified (Craig) DH: T_i = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(q_i) Tz(d_i), rows
// (a_{i-1}, alpha_{i-1}, d_i) below, then the flange Tz(0.107). Rz and Tz commute, so joint i
// is placed at Rx(alpha_{i-1}) Tx(a_{i-1}) Tz(d_i) in joint i-1's frame and rotates about z.
static Robot make_panda()
{
    const double h = M_PI / 2;
    const double rows[7][3] = {
        {0.0, 0.0, 0.333}, {0.0, -h, 0.0},          {0.0, h, 0.316}, {0.0825, h, 0.0},
        {-0.0825, -h, 0.384}, {0.0, h, 0.0}, {0.088, h, 0.0},
    };
    Robot r;
    pinocchio::JointIndex parent = 0;
    for (int i = 0; i < 7; ++i)
    {
        const double a = rows[i][0], alpha = rows[i][1], d = rows[i][2];
        const SE3 placement = Rx(alpha) * Tx(a) * Tz(d);
        parent = r.model.addJoint(parent, pinocchio::JointModelRZ(), placement, "q" + std::to_string(i + 1));
    }
    r.last = parent;
    r.tool = Tz(0.107);
    r.model.addFrame(pinocchio::Frame("tool", parent, r.tool, pinocchio::OP_FRAME));
    return r;
}

// ---------------------------------------------------------------------------------------------
// Sanity output (JSON): tool transform, spatial (WORLD) Jacobian, geometric Jacobian (tool
// point, base axes = LOCAL_WORLD_ALIGNED at the flange) and its singular values.

static void json_matrix(FILE *f, const Eigen::MatrixXd &m)
{
    std::fprintf(f, "[");
    for (int i = 0; i < m.rows(); ++i)
    {
        std::fprintf(f, "%s[", i ? "," : "");
        for (int j = 0; j < m.cols(); ++j) std::fprintf(f, "%s%.17g", j ? "," : "", m(i, j));
        std::fprintf(f, "]");
    }
    std::fprintf(f, "]");
}

static void sanity(FILE *f, const char *name, Robot &r, const Eigen::VectorXd &q, bool last)
{
    Data data(r.model);
    pinocchio::forwardKinematics(r.model, data, q);
    const SE3 oMtool = data.oMi[r.last] * r.tool;
    pinocchio::computeJointJacobians(r.model, data, q);
    Eigen::MatrixXd Jg = Eigen::MatrixXd::Zero(6, r.model.nv);
    pinocchio::getFrameJacobian(r.model, data, r.last, r.tool, pinocchio::LOCAL_WORLD_ALIGNED, Jg);
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(Jg);
    std::fprintf(f, "  \"%s\": {\n    \"q\": ", name);
    json_matrix(f, q.transpose());
    std::fprintf(f, ",\n    \"base_from_tool\": ");
    json_matrix(f, oMtool.toHomogeneousMatrix());
    std::fprintf(f, ",\n    \"spatial\": ");
    json_matrix(f, data.J);
    std::fprintf(f, ",\n    \"geometric\": ");
    json_matrix(f, Jg);
    std::fprintf(f, ",\n    \"singular_values\": ");
    json_matrix(f, svd.singularValues().transpose());
    std::fprintf(f, "\n  }%s\n", last ? "" : ",");

    // Also on stdout, short.
    const Eigen::Vector3d p = oMtool.translation();
    std::printf("# %s tool position (pinocchio FK): %.17g %.17g %.17g\n", name, p.x(), p.y(), p.z());
}

// ---------------------------------------------------------------------------------------------

int main(int argc, char **argv)
{
    Robot ur5 = make_ur5();
    Robot panda = make_panda();
    Eigen::VectorXd q_ur5(6), q_panda(7);
    q_ur5 << 0.3, -1.1, 1.4, -0.6, 1.2, 0.4;
    q_panda << 0.2, -0.4, 0.1, -2.0, 0.3, 1.7, 0.6;

    if (argc == 3 && std::strcmp(argv[1], "--sanity") == 0)
    {
        FILE *f = std::fopen(argv[2], "w");
        if (!f) { std::perror(argv[2]); return 1; }
        std::fprintf(f, "{\n");
        sanity(f, "ur5", ur5, q_ur5, false);
        sanity(f, "panda", panda, q_panda, true);
        std::fprintf(f, "}\n");
        std::fclose(f);
        return 0;
    }
    const bool svd_too = !(argc == 2 && std::strcmp(argv[1], "--pinocchio-only") == 0);
    const std::string P = std::string("reference/") + PIN_LABEL;

    // --- Pinocchio -------------------------------------------------------------------------
    for (Robot *r : {&ur5, &panda})
    {
        const char *name = (r == &ur5) ? "ur5" : "panda";
        const Eigen::VectorXd &q = (r == &ur5) ? q_ur5 : q_panda;
        const Model &model = r->model;
        Data data(model);
        const pinocchio::JointIndex last = r->last;
        const SE3 tool = r->tool;
        Eigen::MatrixXd J = Eigen::MatrixXd::Zero(6, model.nv);

        // computeJointJacobians(model, data, q): joint placements and the 6 x nv WORLD
        // Jacobian stack data.J (what jaclab calls the spatial Jacobian).
        report(P + "/jacobian/" + name, [&] {
            escape(q.data());
            pinocchio::computeJointJacobians(model, data, q);
            escape(data.J.data());
        });
        // ... + getJointJacobian(last joint, WORLD): the same matrix copied out (J is zeroed
        // by the caller once; WORLD only writes the columns of the joint's support).
        report(P + "/jacobian+get-world/" + name, [&] {
            escape(q.data());
            pinocchio::computeJointJacobians(model, data, q);
            pinocchio::getJointJacobian(model, data, last, pinocchio::WORLD, J);
            escape(J.data());
        });
        // ... + getFrameJacobian(flange, LOCAL_WORLD_ALIGNED): jaclab's geometric Jacobian
        // (velocity of the flange origin and angular velocity, base axes).
        report(P + "/geometric/" + name, [&] {
            escape(q.data());
            pinocchio::computeJointJacobians(model, data, q);
            pinocchio::getFrameJacobian(model, data, last, tool, pinocchio::LOCAL_WORLD_ALIGNED, J);
            escape(J.data());
        });
        // forwardKinematics(model, data, q) + flange placement: jaclab's forward/<robot>.
        report(P + "/forward/" + name, [&] {
            escape(q.data());
            pinocchio::forwardKinematics(model, data, q);
            SE3 oMtool = data.oMi[last] * tool;
            escape(&oMtool);
        });
    }

    if (!svd_too) return 0;

    // --- Eigen SVDs of the geometric Jacobians at the poses ----------------------------------
    Eigen::Matrix<double, 6, 6> J6;
    Eigen::Matrix<double, 6, 7> J7;
    {
        Data d(ur5.model);
        pinocchio::computeJointJacobians(ur5.model, d, q_ur5);
        Eigen::MatrixXd J = Eigen::MatrixXd::Zero(6, 6);
        pinocchio::getFrameJacobian(ur5.model, d, ur5.last, ur5.tool, pinocchio::LOCAL_WORLD_ALIGNED, J);
        J6 = J;
    }
    {
        Data d(panda.model);
        pinocchio::computeJointJacobians(panda.model, d, q_panda);
        Eigen::MatrixXd J = Eigen::MatrixXd::Zero(6, 7);
        pinocchio::getFrameJacobian(panda.model, d, panda.last, panda.tool, pinocchio::LOCAL_WORLD_ALIGNED, J);
        J7 = J;
    }
    const int full = Eigen::ComputeFullU | Eigen::ComputeFullV;
    const Eigen::MatrixXd J6d = J6, J7d = J7;

    report("reference/eigen/jacobisvd-full/ur5-6x6", [&] {
        escape(J6.data());
        Eigen::JacobiSVD<Eigen::Matrix<double, 6, 6>> svd(J6, full);
        escape(&svd);
    });
    report("reference/eigen/jacobisvd-values/ur5-6x6", [&] {
        escape(J6.data());
        Eigen::JacobiSVD<Eigen::Matrix<double, 6, 6>> svd(J6);
        escape(&svd);
    });
    report("reference/eigen/jacobisvd-full/panda-6x7", [&] {
        escape(J7.data());
        Eigen::JacobiSVD<Eigen::Matrix<double, 6, 7>> svd(J7, full);
        escape(&svd);
    });
    // Dynamic-size (heap) versions: the SVD object is built once, `compute` reuses its storage.
    {
        Eigen::JacobiSVD<Eigen::MatrixXd> svd(6, 6, full);
        report("reference/eigen/jacobisvd-full-dynamic/ur5-6x6", [&] {
            escape(J6d.data());
            svd.compute(J6d, full);
            escape(&svd);
        });
    }
    {
        Eigen::JacobiSVD<Eigen::MatrixXd> svd(6, 7, full);
        report("reference/eigen/jacobisvd-full-dynamic/panda-6x7", [&] {
            escape(J7d.data());
            svd.compute(J7d, full);
            escape(&svd);
        });
    }
    // BDCSVD: below 16 columns Eigen 3.4 hands the problem to JacobiSVD internally, so this
    // is JacobiSVD plus BDCSVD's bookkeeping (and heap allocations).
    report("reference/eigen/bdcsvd-full/ur5-6x6", [&] {
        escape(J6.data());
        Eigen::BDCSVD<Eigen::Matrix<double, 6, 6>> svd(J6, full);
        escape(&svd);
    });
    report("reference/eigen/bdcsvd-full/panda-6x7", [&] {
        escape(J7.data());
        Eigen::BDCSVD<Eigen::Matrix<double, 6, 7>> svd(J7, full);
        escape(&svd);
    });
    return 0;
}
