//! The general document (`docs/model-format.md`) of a cart pendulum, built as data: frames
//! `Bi` (angle `q(i+1)` about `I.z`, angular velocity `u(i+1) I.z`), points `P0` (at
//! `q0 I.x`, velocity `u0 I.x`) and `P(i+1) = Pi + li Bi.x` (two-point theorem in `Bi`),
//! particles `Pai` of mass `mi` at `Pi`, the input force `f I.x` on the cart and gravity
//! `−g I.y`; upright (`qᵢ = π/2`) as the operating point, and the seed's starts.

use super::{CartPendulumSpec, state_names};
use crate::model::{
    Doc, FrameDecl, Kinematics, LoadDecl, NameLists, NumOrExpr, OpPointDecl, Ordered, ParticleDecl,
    PointDecl, SimulationDecl, StartDecl, StateSpec, VisualDecl,
};
use toml::Spanned;

/// A value built in code (no position in any file).
fn v<T>(x: T) -> Spanned<T> {
    Spanned::new(0..0, x)
}

/// A section that is present (the reader takes a `0..0` span for a section left out).
fn present<T>(x: T) -> Spanned<T> {
    Spanned::new(0..1, x)
}

fn s(x: impl Into<String>) -> Spanned<String> {
    v(x.into())
}

fn names(items: &[String]) -> Vec<Spanned<String>> {
    items.iter().map(|n| s(n.as_str())).collect()
}

fn numbers(xs: &[f64]) -> StateSpec {
    StateSpec::List(xs.iter().map(|x| v(NumOrExpr::Num(*x))).collect())
}

fn each(keys: &[String], x: f64) -> StateSpec {
    StateSpec::Table(Ordered(
        keys.iter()
            .map(|k| (s(k.as_str()), v(NumOrExpr::Num(x))))
            .collect(),
    ))
}

fn frame(i: usize) -> Spanned<FrameDecl> {
    let k = i + 1;
    v(FrameDecl {
        name: s(format!("B{i}")),
        parent: Some(s("I")),
        axis: Some(s("I.z")),
        angle: Some(s(format!("q{k}"))),
        body: None,
        space: None,
        angles: None,
        ang_vel: Some(s(format!("u{k}*I.z"))),
        ang_vel_in: None,
    })
}

fn points(n: usize) -> Vec<Spanned<PointDecl>> {
    let cart = v(PointDecl {
        name: s("P0"),
        origin: Some(s("O")),
        pos: Some(s("q0*I.x")),
        vel: Some(s("u0*I.x")),
        v2pt: None,
    });
    let bobs = (0..n).map(|i| {
        v(PointDecl {
            name: s(format!("P{}", i + 1)),
            origin: Some(s(format!("P{i}"))),
            pos: Some(s(format!("l{i}*B{i}.x"))),
            vel: None,
            v2pt: Some(v(vec![s(format!("P{i}")), s(format!("B{i}"))])),
        })
    });
    std::iter::once(cart).chain(bobs).collect()
}

fn simulation(spec: &CartPendulumSpec, u: &[String]) -> SimulationDecl {
    let mut sim = SimulationDecl {
        t_end: Some(v(spec.t_end)),
        points: Some(v(spec.points as i64)),
        q0: spec.q0.as_deref().map(|q0| v(numbers(q0))),
        ..SimulationDecl::default()
    };
    match &spec.u0 {
        Some(u0) => sim.u0 = Some(v(numbers(u0))),
        None => {
            // The seed's starts: every speed 1e-3 open loop, 1 under LQR.
            sim.u0 = Some(v(each(u, 1e-3)));
            sim.lqr = Some(v(StartDecl {
                q0: None,
                u0: Some(v(each(u, 1.0))),
            }));
        }
    }
    sim
}

/// The general document of the cart pendulum `spec` (see the module docs); its controller
/// is left out (the reader's default; a shorthand sets its own on the model).
pub(crate) fn document(spec: &CartPendulumSpec) -> Doc {
    let n = spec.links();
    let (q, u) = state_names(n);
    let mut parameters = vec![(s("g"), v(spec.g)), (s("m0"), v(spec.m[0]))];
    for i in 0..n {
        parameters.push((s(format!("l{i}")), v(spec.l[i])));
        parameters.push((s(format!("m{}", i + 1)), v(spec.m[i + 1])));
    }
    let upright = (1..=n).map(|i| (s(format!("q{i}")), v(NumOrExpr::Expr("pi/2".into()))));
    Doc {
        name: s(spec.name.as_str()),
        description: Some(s(format!(
            "the seed: a {n}-link pendulum on a sliding cart, angles from I.x (upright = pi/2)"
        ))),
        inertial_frame: Some(s("I")),
        origin: Some(s("O")),
        gravity: Some(s("-g*I.y")),
        parameters: Some(v(Ordered(parameters))),
        inputs: Some(v(Ordered(vec![(s("f"), v(0.0))]))),
        expressions: None,
        coordinates: present(NameLists {
            independent: names(&q),
            dependent: vec![],
        }),
        speeds: present(NameLists {
            independent: names(&u),
            dependent: vec![],
        }),
        kinematics: present(Kinematics {
            equations: (0..=n).map(|i| s(format!("q{i}' - u{i}"))).collect(),
        }),
        frames: (0..n).map(frame).collect(),
        points: points(n),
        particles: (0..=n)
            .map(|i| {
                v(ParticleDecl {
                    name: s(format!("Pa{i}")),
                    point: Some(s(format!("P{i}"))),
                    mass: s(format!("m{i}")),
                })
            })
            .collect(),
        bodies: vec![],
        loads: vec![v(LoadDecl {
            point: Some(s("P0")),
            force: Some(s("f*I.x")),
            frame: None,
            torque: None,
        })],
        joints: vec![],
        actuators: vec![],
        constraints: None,
        outputs: None,
        constraint_forces: None,
        operating_point: Some(v(OpPointDecl {
            q: Some(v(Ordered(upright.collect()))),
            u: None,
            r: None,
        })),
        controller: None,
        simulation: Some(v(simulation(spec, &u))),
        visual: Some(v(VisualDecl {
            chains: vec![v((0..=n).map(|i| s(format!("P{i}"))).collect())],
            boxes: vec![s("P0")],
            view: Some(s("xy")),
            shapes: vec![],
            camera: None,
        })),
        report: None,
        events: vec![],
    }
}
