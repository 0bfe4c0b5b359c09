"""The seed's chain (a cart and n links in a plane) in Pinocchio and in MuJoCo, and the
change of coordinates between them and pydy-rs.

pydy-rs's seed (codegen/src/systems/cart_pendulum.rs): the cart P0 (mass m0) slides along
I.x with coordinate q0; link i (i = 0..n-1) is turned by the ABSOLUTE angle q(i+1) from I.x
about I.z, its bob P(i+1) (mass m(i+1), a particle) sits at P(i) + l(i) B(i).x; gravity -g
I.y on every particle, the input force f I.x on the cart. Parameters in the seed's order
p = [g, m0, l0, m1, l1, ..., l(n-1), mn].

Pinocchio and MuJoCo measure each hinge RELATIVE to its parent: phi1 = theta1,
phi(i) = theta(i) - theta(i-1), the same linear map T for speeds and accelerations. With
S = diag(T, T) on x = [q; u], xdot_rel = S xdot_abs, so the state Jacobians satisfy
A_abs = S^-1 A_rel S.

Used by anchor_check.py (the check, run by tests/anchor_check.rs) and anchor_time.py.
"""

import numpy as np


def unpack(p):
    """(g, masses m0..mn, lengths l0..l(n-1)) from the seed's parameter vector."""
    p = np.asarray(p, dtype=float)
    n = (len(p) - 2) // 2
    g, m0 = p[0], p[1]
    lengths = p[2::2][:n]
    masses = np.concatenate([[m0], p[3::2][:n]])
    return g, masses, lengths


def rel_map(n):
    """T (size n+1): cart coordinate unchanged, link angles absolute -> relative."""
    t = np.eye(n + 1)
    for i in range(2, n + 1):
        t[i, i - 1] = -1.0
    return t


def to_rel(q, u):
    """(q_rel, u_rel) from pydy-rs's absolute (q, u)."""
    t = rel_map(len(q) - 1)
    return t @ np.asarray(q, float), t @ np.asarray(u, float)


def accel_to_abs(a_rel):
    """Accelerations (or any rate of u) from relative back to absolute angles."""
    t = rel_map(len(a_rel) - 1)
    return np.linalg.solve(t, np.asarray(a_rel, float))


def jacobian_to_abs(a_rel):
    """A_abs = S^-1 A_rel S, S = diag(T, T): the state Jacobian in absolute angles."""
    nx = a_rel.shape[0]
    t = rel_map(nx // 2 - 1)
    s = np.zeros((nx, nx))
    s[: nx // 2, : nx // 2] = t
    s[nx // 2 :, nx // 2 :] = t
    return np.linalg.solve(s, a_rel @ s)


# ----- Pinocchio -------------------------------------------------------------------------


def pinocchio_model(p):
    """A prismatic-x joint for the cart, then n revolute-z joints, each placed at the tip
    of the previous link; every body a point mass (zero rotational inertia); gravity
    (0, -g, 0)."""
    import pinocchio as pin

    g, masses, lengths = unpack(p)
    model = pin.Model()
    zero3 = np.zeros((3, 3))
    jid = model.addJoint(0, pin.JointModelPX(), pin.SE3.Identity(), "cart")
    model.appendBodyToJoint(jid, pin.Inertia(masses[0], np.zeros(3), zero3), pin.SE3.Identity())
    placement = pin.SE3.Identity()
    for i, li in enumerate(lengths):
        jid = model.addJoint(jid, pin.JointModelRZ(), placement, f"link{i}")
        lever = np.array([li, 0.0, 0.0])
        model.appendBodyToJoint(jid, pin.Inertia(masses[i + 1], lever, zero3), pin.SE3.Identity())
        placement = pin.SE3(np.eye(3), lever)
    model.gravity.linear = np.array([0.0, -g, 0.0])
    return model


def pinocchio_eval(p, q, u, f):
    """(udot, A) in pydy-rs's absolute angles from Pinocchio's `aba` and
    `computeABADerivatives` at the state (q, u) with cart force f."""
    import pinocchio as pin

    model = pinocchio_model(p)
    data = model.createData()
    qr, ur = to_rel(q, u)
    tau = np.zeros(model.nv)
    tau[0] = f
    a_rel = pin.aba(model, data, qr, ur, tau).copy()
    pin.computeABADerivatives(model, data, qr, ur, tau)
    nv = model.nv
    jac = np.zeros((2 * nv, 2 * nv))
    jac[:nv, nv:] = np.eye(nv)
    jac[nv:, :nv] = data.ddq_dq
    jac[nv:, nv:] = data.ddq_dv
    return accel_to_abs(a_rel), jacobian_to_abs(jac)


# ----- MuJoCo ----------------------------------------------------------------------------

# MuJoCo refuses a body inertia at or below 1e-15: the MJCF gives this, and `mujoco_model`
# sets every body_inertia to zero after loading, so the bodies are exact point masses.
_PLACEHOLDER_INERTIA = 1e-14


def mjcf(p):
    """The chain as MJCF: a slider along x and hinges about z, nested bodies, point masses
    at each link's tip, no geoms, contacts off, no damping, armature or friction (MuJoCo's
    defaults, written out), gravity (0, -g, 0)."""
    g, masses, lengths = unpack(p)
    g, masses, lengths = float(g), [float(m) for m in masses], [float(li) for li in lengths]
    d = _PLACEHOLDER_INERTIA
    inertia = f'diaginertia="{d} {d} {d}"'
    joint = 'damping="0" armature="0" frictionloss="0" stiffness="0"'
    parts = [
        '<mujoco model="cart_chain">',
        '<compiler angle="radian" inertiafromgeom="false"/>',
        f'<option gravity="0 {-g!r} 0" integrator="Euler"><flag contact="disable"/></option>',
        "<worldbody>",
        '<body name="cart" pos="0 0 0">',
        f'<joint name="x" type="slide" axis="1 0 0" {joint}/>',
        f'<inertial pos="0 0 0" mass="{masses[0]!r}" {inertia}/>',
    ]
    pos = 0.0
    for i, li in enumerate(lengths):
        parts.append(f'<body name="link{i}" pos="{pos!r} 0 0">')
        parts.append(f'<joint name="q{i + 1}" type="hinge" axis="0 0 1" {joint}/>')
        parts.append(f'<inertial pos="{li!r} 0 0" mass="{masses[i + 1]!r}" {inertia}/>')
        pos = li
    parts.append("</body>" * (len(lengths) + 1))
    parts.append("</worldbody></mujoco>")
    return "\n".join(parts)


def mujoco_model(p):
    """The loaded MjModel with exact point masses (body_inertia zeroed)."""
    import mujoco

    m = mujoco.MjModel.from_xml_string(mjcf(p))
    m.body_inertia[:] = 0.0
    return m


def mujoco_eval(p, q, u, f):
    """udot in pydy-rs's absolute angles from `mj_forward` (qacc) with qfrc_applied[0] = f."""
    import mujoco

    m = mujoco_model(p)
    d = mujoco.MjData(m)
    qr, ur = to_rel(q, u)
    d.qpos[:] = qr
    d.qvel[:] = ur
    d.qfrc_applied[0] = f
    mujoco.mj_forward(m, d)
    return accel_to_abs(d.qacc.copy())
