// Pinocchio on the seed's chain (benches/compare/anchor_models.py describes the model and
// its relative joint angles): times `aba` and `computeABADerivatives` at one state.
//
// stdin: n, the seed's parameters p (2n + 2: g, m0, l0, m1, ..., l(n-1), mn), q and v in
// Pinocchio's relative angles (n + 1 each), the cart force f.
// stdout: JSON lines (timing.h), and the accelerations `aba` gives ("udot_rel").
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/aba-derivatives.hpp>
#include <pinocchio/multibody.hpp>

#include <cstdio>
#include <vector>

extern "C" {
#include "timing.h"
}

namespace pin = pinocchio;

struct Ctx {
    const pin::Model *model;
    pin::Data *data;
    Eigen::VectorXd q, v, tau;
};

static void call_aba(void *c) {
    Ctx *x = static_cast<Ctx *>(c);
    pin::aba(*x->model, *x->data, x->q, x->v, x->tau);
    asm volatile("" : : "r"(x->data->ddq.data()) : "memory");
}

static void call_aba_derivatives(void *c) {
    Ctx *x = static_cast<Ctx *>(c);
    pin::computeABADerivatives(*x->model, *x->data, x->q, x->v, x->tau);
    asm volatile("" : : "r"(x->data->ddq_dq.data()) : "memory");
}

int main() {
    int n;
    if (std::scanf("%d", &n) != 1 || n < 1) return 2;
    std::vector<double> p(2 * n + 2);
    for (auto &x : p)
        if (std::scanf("%lf", &x) != 1) return 2;
    Eigen::VectorXd q(n + 1), v(n + 1), tau = Eigen::VectorXd::Zero(n + 1);
    for (int i = 0; i <= n; i++)
        if (std::scanf("%lf", &q[i]) != 1) return 2;
    for (int i = 0; i <= n; i++)
        if (std::scanf("%lf", &v[i]) != 1) return 2;
    if (std::scanf("%lf", &tau[0]) != 1) return 2;

    pin::Model model;
    const Eigen::Matrix3d zero = Eigen::Matrix3d::Zero();
    pin::JointIndex j = model.addJoint(0, pin::JointModelPX(), pin::SE3::Identity(), "cart");
    model.appendBodyToJoint(j, pin::Inertia(p[1], Eigen::Vector3d::Zero(), zero), pin::SE3::Identity());
    pin::SE3 placement = pin::SE3::Identity();
    for (int i = 0; i < n; i++) {
        double li = p[2 + 2 * i], mi = p[3 + 2 * i];
        j = model.addJoint(j, pin::JointModelRZ(), placement, "link" + std::to_string(i));
        Eigen::Vector3d lever(li, 0.0, 0.0);
        model.appendBodyToJoint(j, pin::Inertia(mi, lever, zero), pin::SE3::Identity());
        placement = pin::SE3(Eigen::Matrix3d::Identity(), lever);
    }
    model.gravity.linear(Eigen::Vector3d(0.0, -p[0], 0.0));
    pin::Data data(model);

    Ctx ctx{&model, &data, q, v, tau};
    pin::aba(model, data, q, v, tau);
    anchor_print_vec("pinocchio", n, "udot_rel", data.ddq.data(), n + 1);
    anchor_time("pinocchio_aba", n, call_aba, &ctx);
    anchor_time("pinocchio_aba_derivatives", n, call_aba_derivatives, &ctx);
    return 0;
}
