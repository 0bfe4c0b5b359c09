//! What a model is at its parameter values: the operating point, the simulation's starts,
//! masses, and setting one parameter (`--param`, sweeps).
//!
//! The rules of a model's *form* (kinematics linear in q̇ and solvable, constraint counts,
//! velocity constraints linear in u: [`super::check`]) are checked once, when the model is
//! read. A new parameter value re-checks only what depends on values: every mass finite and
//! not negative, the operating point and the starts finite. A value that makes a matrix singular
//! (a length of zero, say) shows up where that matrix is solved, as a runtime error there.

use super::api::Model;
use super::error::{ModelError, ModelErrorKind, quote};
use super::lower::Names;
use super::meaning::Sym;
use super::schema::{Doc, NumOrExpr, StateSpec};
use super::sections::Constants;
use super::source::Src;
use super::{OperatingPoint, Simulation, SimulationSetup};
use toml::Spanned;

/// Where a name sits among the coordinates / speeds / inputs (for tables by name).
fn coord(s: Sym) -> Option<usize> {
    if let Sym::Coord(i) = s { Some(i) } else { None }
}
fn speed(s: Sym) -> Option<usize> {
    if let Sym::Speed(i) = s { Some(i) } else { None }
}
fn input(s: Sym) -> Option<usize> {
    if let Sym::Input(i) = s { Some(i) } else { None }
}

/// Every particle's and body's mass at the values of `c` is finite and not negative (zero:
/// a massless body or particle, docs/model-format.md's third version).
pub(super) fn check_masses(c: &Constants<'_>, doc: &Doc) -> Result<(), ModelError> {
    let particles = doc.particles.iter().map(|p| &p.get_ref().mass);
    let bodies = doc.bodies.iter().map(|b| &b.get_ref().mass);
    for e in particles.chain(bodies) {
        let what = format!("mass {}", quote(e.get_ref()));
        let v = c.value(
            &Spanned::new(e.span(), NumOrExpr::Expr(e.get_ref().clone())),
            &what,
        )?;
        if !v.is_finite() || v < 0.0 {
            return Err(c.src.in_expr(
                e,
                0,
                ModelErrorKind::Value,
                format!(
                    "mass {} = {v} at the parameter values; a mass must be finite and not \
                     negative (0 for a massless body or particle)",
                    quote(e.get_ref())
                ),
            ));
        }
    }
    Ok(())
}

/// The `[inputs]` defaults, in file order: the inputs' values wherever none is given.
pub(super) fn input_defaults(doc: &Doc) -> Vec<f64> {
    doc.inputs.as_ref().map_or(vec![], |t| {
        t.get_ref().0.iter().map(|(_, v)| *v.get_ref()).collect()
    })
}

/// The operating point's `q`, `u`, `r` at the values of `c`: `q` and `u` are 0 where not
/// given, `r` its `[inputs]` default.
pub(super) fn operating_point(c: &Constants<'_>, doc: &Doc) -> Result<OperatingPoint, ModelError> {
    let c_n = doc.coordinates.get_ref();
    let s_n = doc.speeds.get_ref();
    let nq = c_n.independent.len() + c_n.dependent.len();
    let nu = s_n.independent.len() + s_n.dependent.len();
    let mut op = OperatingPoint {
        q: vec![0.0; nq],
        u: vec![0.0; nu],
        r: input_defaults(doc),
    };
    if let Some(o) = &doc.operating_point {
        let o = o.get_ref();
        if let Some(t) = &o.q {
            op.q = c.table(
                t.get_ref(),
                "operating_point.q",
                coord,
                "coordinates",
                &op.q,
            )?;
        }
        if let Some(t) = &o.u {
            op.u = c.table(t.get_ref(), "operating_point.u", speed, "speeds", &op.u)?;
        }
        if let Some(t) = &o.r {
            op.r = c.table(t.get_ref(), "operating_point.r", input, "inputs", &op.r)?;
        }
    }
    Ok(op)
}

/// The simulation's starts at the values of `c`: `[simulation]`'s `q0`/`u0` (default: the
/// operating point) and `[simulation.lqr]`'s (default: the open loop's).
pub(super) fn starts(
    c: &Constants<'_>,
    doc: &Doc,
    op: &OperatingPoint,
    times: &Simulation,
) -> Result<SimulationSetup, ModelError> {
    let nqi = doc.coordinates.get_ref().independent.len();
    let nui = doc.speeds.get_ref().independent.len();
    let sim = doc.simulation.as_ref().map(|s| s.get_ref());
    let pick = |spec: Option<&Spanned<StateSpec>>, what: &str, q: bool, default: &[f64]| match spec
    {
        Some(s) if q => c.state(s, what, coord, "coordinates", default, nqi),
        Some(s) => c.state(s, what, speed, "speeds", default, nui),
        None => Ok(default.to_vec()),
    };
    let q0 = pick(
        sim.and_then(|s| s.q0.as_ref()),
        "simulation.q0",
        true,
        &op.q,
    )?;
    let u0 = pick(
        sim.and_then(|s| s.u0.as_ref()),
        "simulation.u0",
        false,
        &op.u,
    )?;
    let lqr = sim.and_then(|s| s.lqr.as_ref()).map(|l| l.get_ref());
    let lqr_q0 = pick(
        lqr.and_then(|l| l.q0.as_ref()),
        "simulation.lqr.q0",
        true,
        &q0,
    )?;
    let lqr_u0 = pick(
        lqr.and_then(|l| l.u0.as_ref()),
        "simulation.lqr.u0",
        false,
        &u0,
    )?;
    Ok(SimulationSetup {
        t_end: times.t_end,
        points: times.points,
        q0,
        u0,
        lqr_q0,
        lqr_u0,
    })
}

impl Model {
    /// Set a parameter's value (`--param NAME=VALUE`, one value of a sweep). What depends on
    /// values is checked again (masses positive, operating point and starts finite; see the
    /// module docs); unknown names list the known ones. On error the model is unchanged.
    pub fn set_parameter(&mut self, name: &str, value: f64) -> Result<(), ModelError> {
        let names = self.parameter_names();
        let Some(i) = names.iter().position(|n| n == name) else {
            return Err(ModelError::whole_file(
                &self.path,
                ModelErrorKind::Name,
                format!(
                    "{} is not a parameter of {}; its parameters are: {}",
                    quote(name),
                    self.name,
                    names.join(", ")
                ),
            ));
        };
        if !value.is_finite() {
            return Err(ModelError::whole_file(
                &self.path,
                ModelErrorKind::Value,
                format!("parameter {name} = {value} must be finite"),
            ));
        }
        let mut values = self.values.clone();
        values[i] = value;
        let (src, names, _) = self.constants();
        let c = Constants {
            src,
            names,
            values: &values,
            defs: &self.defs,
        };
        let with = |e: ModelError| {
            ModelError::whole_file(&self.path, e.kind, format!("with {name} = {value}: {e}"))
        };
        check_masses(&c, &self.doc).map_err(with)?;
        let op = operating_point(&c, &self.doc).map_err(with)?;
        starts(&c, &self.doc, &op, &self.simulation).map_err(with)?;
        super::visual::shapes_at(&c, &self.doc, &self.visual).map_err(with)?;
        self.values = values;
        Ok(())
    }

    /// The current parameter values, in [`Model::parameter_names`] order.
    pub fn parameters(&self) -> Vec<f64> {
        self.values.clone()
    }

    /// The evaluator of constant expressions at the current values, in pieces.
    pub(super) fn constants(&self) -> (Src<'_>, &Names, &[f64]) {
        (
            Src {
                path: &self.path,
                text: &self.text,
            },
            &self.names,
            &self.values,
        )
    }

    /// The value of a constant expression at the current parameter values (tests).
    #[cfg(test)]
    pub(crate) fn constant(&self, e: &str) -> f64 {
        let (src, names, values) = self.constants();
        let v = Spanned::new(0..0, NumOrExpr::Expr(e.into()));
        let defs = &self.defs;
        Constants {
            src,
            names,
            values,
            defs,
        }
        .value(&v, "test")
        .unwrap()
    }

    /// The operating point at the current parameter values.
    pub fn operating_point(&self) -> OperatingPoint {
        let (src, names, values) = self.constants();
        let defs = &self.defs;
        let c = Constants {
            src,
            names,
            values,
            defs,
        };
        operating_point(&c, &self.doc).unwrap_or_else(|_| OperatingPoint {
            q: vec![0.0; self.nq()],
            u: vec![0.0; self.nu()],
            r: input_defaults(&self.doc),
        })
    }

    /// The `[inputs]` defaults in `INPUTS` order: the inputs' values wherever none is given
    /// (an `eval` case without `r`, an operating point that leaves an input out, the inputs
    /// of a simulation that `[simulation.inputs]` does not drive).
    pub fn input_defaults(&self) -> Vec<f64> {
        input_defaults(&self.doc)
    }

    /// `[simulation]` with every default filled in, at the current parameter values.
    pub fn simulation(&self) -> SimulationSetup {
        let (src, names, values) = self.constants();
        let defs = &self.defs;
        let c = Constants {
            src,
            names,
            values,
            defs,
        };
        let op = self.operating_point();
        starts(&c, &self.doc, &op, &self.simulation).unwrap_or_else(|_| SimulationSetup {
            t_end: self.simulation.t_end,
            points: self.simulation.points,
            q0: op.q.clone(),
            u0: op.u.clone(),
            lqr_q0: op.q.clone(),
            lqr_u0: op.u,
        })
    }

    /// The initial state `x0 = [q0; u0]` of the open loop, or of the closed loop
    /// (`[simulation.lqr]`).
    pub fn initial_state(&self, closed_loop: bool) -> Vec<f64> {
        let s = self.simulation();
        if closed_loop {
            s.lqr_q0.into_iter().chain(s.lqr_u0).collect()
        } else {
            s.q0.into_iter().chain(s.u0).collect()
        }
    }
}
