//! A model's events as the runtime's event detector: the `[[events]]` expressions (and any
//! extra ones, `simulate --stop-when`) compiled once by [`Model::event_programs`] into IR
//! programs, run through the IR interpreter at every evaluation (no parsing per step; the
//! runtime does not depend on the compiler, this facade joins the two).

use pydy_codegen::ir::{Args, Program, interpret_into};
use pydy_codegen::model::{EventDirection, ExtraEvent, Model, ModelError};
use pydy_runtime::sim::{Direction, Event, Events};

/// The compiled events of a model.
#[derive(Clone, Debug)]
pub struct CompiledEvents {
    /// Name, direction and terminal flag of each event, in order.
    pub specs: Vec<(String, EventDirection, bool)>,
    programs: Vec<Program>,
    nq: usize,
}

impl CompiledEvents {
    /// The model's `[[events]]`, then `extra` (terminal).
    pub fn new(model: &Model, extra: &[ExtraEvent]) -> Result<Self, ModelError> {
        let programs = model.event_programs(extra)?;
        let mut specs: Vec<(String, EventDirection, bool)> = model
            .events()
            .into_iter()
            .map(|e| (e.name, e.direction, e.terminal))
            .collect();
        specs.extend(extra.iter().map(|e| (e.name.clone(), e.direction, true)));
        Ok(Self {
            specs,
            programs,
            nq: model.nq(),
        })
    }

    /// No events?
    pub fn is_empty(&self) -> bool {
        self.specs.is_empty()
    }

    /// The value of event `k` at `(t, x, r)` with parameters `p` (for tests and reports).
    pub fn value(&self, k: usize, t: f64, x: &[f64], r: &[f64], p: &[f64]) -> f64 {
        let mut scratch = Vec::new();
        let mut out = [0.0];
        run(
            &self.programs[k],
            self.nq,
            (t, x, r, p),
            &mut scratch,
            &mut out,
        );
        out[0]
    }

    /// A fresh detector for one run (each event with its own interpreter scratch).
    pub fn detector(&self) -> Events<'_> {
        let nq = self.nq;
        let events = self
            .specs
            .iter()
            .zip(&self.programs)
            .map(|((name, dir, terminal), prog)| {
                let mut scratch = Vec::new();
                let mut out = [0.0];
                Event {
                    name: name.clone(),
                    direction: match dir {
                        EventDirection::Rising => Direction::Rising,
                        EventDirection::Falling => Direction::Falling,
                        EventDirection::Both => Direction::Both,
                    },
                    terminal: *terminal,
                    g: Box::new(move |t: f64, x: &[f64], r: &[f64], p: &[f64]| {
                        run(prog, nq, (t, x, r, p), &mut scratch, &mut out);
                        out[0]
                    }),
                }
            })
            .collect();
        Events::new(events)
    }
}

fn run(
    prog: &Program,
    nq: usize,
    (t, x, r, p): (f64, &[f64], &[f64], &[f64]),
    scratch: &mut Vec<f64>,
    out: &mut [f64],
) {
    let args = Args {
        q: &x[..nq],
        u: &x[nq..],
        r,
        t,
        p,
        v: &[],
    };
    interpret_into(prog, &args, scratch, out);
}
