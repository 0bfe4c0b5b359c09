//! Events: zero crossings of scalar functions `g(t, x, r, p)` along a simulation, located on
//! the integrator's dense output (HNW I, §II.6, "event location"; Shampine & Thompson).
//!
//! After every accepted step `[tₙ, tₙ₊₁]` the detector evaluates each `g` on the step's
//! interpolant `x(t)` (and the controller's `r(t, x(t))`) at [`Events::samples`] equally
//! spaced interior points and the end, so a crossing is found even when the step jumps past
//! it, and two crossings within one step are told apart when a sample falls between them
//! (crossings closer than `h / samples` within one step can cancel: a limit of any
//! sampling detector). In a sub-interval where `g` changes sign in the event's direction,
//! the crossing is located by the Illinois variant of regula falsi (superlinear, always
//! bracketing) on `t ↦ g(t, x(t), r)` until the bracket is narrower than
//! [`Events::time_tolerance`]; the reported time is the bracket's end where `g` has its new
//! sign (so `g` has crossed at the reported time and state).
//!
//! A crossing is a change of the sign of `g` from the last non-zero value: `g = 0` exactly at
//! the start does not count, and a zero followed by the old sign is not a crossing. `Rising`
//! events fire on `−` to `+`, `Falling` on `+` to `−`, `Both` on either. A terminal event
//! ends the integration at its time (outputs after it are not produced); every event found
//! before it, in time order, is recorded ([`EventHit`]).

use crate::ode::DenseStep;

/// Which sign changes of `g` are events.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// `g` goes from negative to positive.
    Rising,
    /// `g` goes from positive to negative.
    Falling,
    /// Either.
    Both,
}

impl Direction {
    /// Does a change from sign `from` to sign `to` (±1) fire?
    fn fires(self, from: f64, to: f64) -> bool {
        match self {
            Direction::Rising => from < 0.0 && to > 0.0,
            Direction::Falling => from > 0.0 && to < 0.0,
            Direction::Both => from * to < 0.0,
        }
    }
}

/// The controller's inputs `r(t, x)`, written into the last argument.
pub(crate) type Inputs<'a> = dyn FnMut(f64, &[f64], &mut [f64]) + 'a;

/// An event function `g(t, x, r, p)`.
pub type EventFn<'a> = Box<dyn FnMut(f64, &[f64], &[f64], &[f64]) -> f64 + 'a>;

/// One event: its name, direction, whether it stops the run, and its function.
pub struct Event<'a> {
    /// The name reported with each crossing.
    pub name: String,
    /// Which crossings count.
    pub direction: Direction,
    /// Stop the integration at the first crossing.
    pub terminal: bool,
    /// `g(t, x, r, p)`.
    pub g: EventFn<'a>,
}

/// A located crossing.
#[derive(Debug, Clone, PartialEq)]
pub struct EventHit {
    /// The event's index in [`Events::new`]'s list.
    pub index: usize,
    /// Its name.
    pub name: String,
    /// Time of the crossing.
    pub t: f64,
    /// State there (from the integrator's interpolant).
    pub state: Vec<f64>,
    /// Whether the run stopped here.
    pub terminal: bool,
}

/// The event detector of one run (see the module documentation).
pub struct Events<'a> {
    events: Vec<Event<'a>>,
    /// Interior sample points per step (default 8).
    pub samples: usize,
    /// Width of the final bracket of a crossing in time (default 1e-12·max(1, |t|)).
    pub time_tolerance: f64,
    hits: Vec<EventHit>,
    // Per event: the sign of the last non-zero value, 0 before there is one.
    sign: Vec<f64>,
    values: Vec<f64>,
    x: Vec<f64>,
    r: Vec<f64>,
}

impl<'a> Events<'a> {
    /// A detector for `events`.
    pub fn new(events: Vec<Event<'a>>) -> Self {
        let m = events.len();
        Self {
            events,
            samples: 8,
            time_tolerance: 1e-12,
            hits: Vec::new(),
            sign: vec![0.0; m],
            values: vec![0.0; m],
            x: Vec::new(),
            r: Vec::new(),
        }
    }

    /// No events at all?
    pub fn is_empty(&self) -> bool {
        self.events.is_empty()
    }

    /// The crossings found, in time order.
    pub fn hits(&self) -> &[EventHit] {
        &self.hits
    }

    /// The crossings found, taken out of the detector.
    pub fn take_hits(&mut self) -> Vec<EventHit> {
        std::mem::take(&mut self.hits)
    }

    /// Starts a run at `(t0, x0)` with inputs `r0`: the signs there.
    pub(crate) fn start(&mut self, t0: f64, x0: &[f64], r0: &[f64], p: &[f64]) {
        self.hits.clear();
        self.x = vec![0.0; x0.len()];
        self.r = vec![0.0; r0.len()];
        for (k, e) in self.events.iter_mut().enumerate() {
            self.sign[k] = sign((e.g)(t0, x0, r0, p));
        }
    }

    /// One accepted step: `inputs(t, x, r)` writes the controller's inputs. Returns the time
    /// of a terminal crossing, if there is one in the step.
    pub(crate) fn step(
        &mut self,
        step: &dyn DenseStep,
        inputs: &mut Inputs<'_>,
        p: &[f64],
    ) -> Option<f64> {
        let (ta, tb) = (step.t_old(), step.t_new());
        let m = self.samples.max(1);
        let mut s_prev = ta;
        for j in 1..=m {
            let s = if j == m {
                tb
            } else {
                ta + (tb - ta) * j as f64 / m as f64
            };
            let mut found: Vec<(f64, usize)> = Vec::new();
            self.eval_all(step, inputs, p, s);
            for k in 0..self.events.len() {
                let g = self.values[k];
                let new = sign(g);
                if new == 0.0 || g.is_nan() {
                    continue;
                }
                let old = self.sign[k];
                self.sign[k] = new;
                if old == 0.0 || old == new || !self.events[k].direction.fires(old, new) {
                    continue;
                }
                let t = self.locate(k, step, inputs, p, (s_prev, s), new);
                found.push((t, k));
            }
            if found.is_empty() {
                s_prev = s;
                continue;
            }
            found.sort_by(|a, b| a.0.total_cmp(&b.0));
            let stop = found
                .iter()
                .find(|(_, k)| self.events[*k].terminal)
                .map(|f| f.0);
            for &(t, k) in &found {
                if stop.is_some_and(|ts| t > ts) {
                    break;
                }
                let mut state = vec![0.0; self.x.len()];
                step.eval(t, &mut state);
                self.hits.push(EventHit {
                    index: k,
                    name: self.events[k].name.clone(),
                    t,
                    state,
                    terminal: self.events[k].terminal,
                });
            }
            if stop.is_some() {
                return stop;
            }
            s_prev = s;
        }
        None
    }

    /// Every event function at time `s` of the step, into `values`.
    fn eval_all(&mut self, step: &dyn DenseStep, inputs: &mut Inputs<'_>, p: &[f64], s: f64) {
        step.eval(s, &mut self.x);
        inputs(s, &self.x, &mut self.r);
        for (v, e) in self.values.iter_mut().zip(&mut self.events) {
            *v = (e.g)(s, &self.x, &self.r, p);
        }
    }

    /// One event function at time `s` of the step.
    fn eval_one(
        &mut self,
        k: usize,
        step: &dyn DenseStep,
        inputs: &mut Inputs<'_>,
        p: &[f64],
        s: f64,
    ) -> f64 {
        step.eval(s, &mut self.x);
        inputs(s, &self.x, &mut self.r);
        (self.events[k].g)(s, &self.x, &self.r, p)
    }

    /// The crossing of event `k` in `[a, b]` where `g(b)` has sign `new` (Illinois).
    fn locate(
        &mut self,
        k: usize,
        step: &dyn DenseStep,
        inputs: &mut Inputs<'_>,
        p: &[f64],
        (mut a, mut b): (f64, f64),
        new: f64,
    ) -> f64 {
        let mut ga = self.eval_one(k, step, inputs, p, a);
        if sign(ga) == new || ga == 0.0 {
            // The sign changed at the step's start (an exact zero there, or a projection).
            return a;
        }
        let mut gb = self.eval_one(k, step, inputs, p, b);
        let mut side = 0i8;
        for _ in 0..200 {
            let tol = self.time_tolerance * b.abs().max(1.0);
            if b - a <= tol {
                break;
            }
            // Regula falsi point, kept inside the bracket; bisection if it is not finite.
            let mut c = b - gb * (b - a) / (gb - ga);
            if !(c > a && c < b) {
                c = 0.5 * (a + b);
            }
            let gc = self.eval_one(k, step, inputs, p, c);
            if gc == 0.0 {
                return c;
            }
            if sign(gc) == new {
                b = c;
                gb = gc;
                if side == 1 {
                    ga *= 0.5;
                }
                side = 1;
            } else {
                a = c;
                ga = gc;
                if side == -1 {
                    gb *= 0.5;
                }
                side = -1;
            }
        }
        b
    }
}

fn sign(v: f64) -> f64 {
    if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ode::{self, Method, OdeRhs, Options};

    /// `ẋ = 1` (every method integrates it exactly, so `x(t) = t` on every interpolant too)
    /// with the detector on its steps.
    struct Line<'a>(Events<'a>);

    impl OdeRhs for Line<'_> {
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&mut self, _t: f64, _x: &[f64], dx: &mut [f64]) {
            dx[0] = 1.0;
        }
        fn wants_dense(&self) -> bool {
            true
        }
        fn dense_step(&mut self, step: &dyn ode::DenseStep) -> Option<f64> {
            self.0.step(step, &mut |_, _, _| {}, &[])
        }
    }

    /// `g = sin(5πx)`: zeros every 0.2 (falling at 0.2, 0.6, …, rising at 0.4, 0.8, …).
    fn wave<'a>(direction: Direction, terminal: bool) -> Event<'a> {
        Event {
            name: "wave".into(),
            direction,
            terminal,
            g: Box::new(|_t, x, _r, _p| (5.0 * std::f64::consts::PI * x[0]).sin()),
        }
    }

    fn run(method: Method, ev: Event<'_>) -> (ode::Solution, Vec<EventHit>) {
        let mut f = Line(Events::new(vec![ev]));
        f.0.start(0.0, &[0.0], &[], &[]);
        let mut o = Options::with_tol(1e-10, 1e-10);
        o.h_max = 0.5;
        let s = ode::solve(method, &mut f, 0.0, &[0.0], &[2.1], &o).unwrap();
        (s, f.0.take_hits())
    }

    const METHODS: [Method; 4] = [
        Method::Rk4 { h: 0.5 },
        Method::Dopri5,
        Method::Dop853,
        Method::Radau5,
    ];

    /// Steps of 0.5 s (RK4's fixed step; the adaptive methods reach their `h_max` = 0.5 on
    /// this exact problem) jump over two or three zeros each, 0.2 s apart and of opposite
    /// directions: all ten in (0, 2.1] are found, in order, each within 1e-10 of 0.2k (the
    /// interpolant is exact here, so only the 1e-12 bracket remains), and the zero at the
    /// start is not an event.
    #[test]
    fn crossings_closer_than_the_step_are_all_found() {
        for method in METHODS {
            let (s, hits) = run(method, wave(Direction::Both, false));
            let mean_step = 2.1 / s.stats.steps as f64;
            assert!(mean_step > 0.2, "{method:?}: {:?}", s.stats);
            let t: Vec<f64> = hits.iter().map(|h| h.t).collect();
            assert_eq!(t.len(), 10, "{method:?}: {t:?}");
            for (k, t) in t.iter().enumerate() {
                let want = 0.2 * (k + 1) as f64;
                assert!((t - want).abs() < 1e-10, "{method:?}: {t} vs {want}");
                assert!((hits[k].state[0] - want).abs() < 1e-10);
            }
            assert_eq!(s.stopped_at, None);
            assert_eq!(s.t, vec![2.1]);
        }
    }

    /// Directions filter: rising only gives 0.4, 0.8, …, 2.0 (five), falling only 0.2, …, 1.8.
    #[test]
    fn directions_filter_crossings() {
        for method in METHODS {
            let (_, up) = run(method, wave(Direction::Rising, false));
            let (_, down) = run(method, wave(Direction::Falling, false));
            let t = |h: &[EventHit]| {
                h.iter()
                    .map(|h| (h.t * 5.0).round() as i64)
                    .collect::<Vec<_>>()
            };
            assert_eq!(t(&up), vec![2, 4, 6, 8, 10], "{method:?}");
            assert_eq!(t(&down), vec![1, 3, 5, 7, 9], "{method:?}");
        }
    }

    /// A terminal rising event stops the integration at its first crossing, 0.4 (inside a
    /// step): the solution's last row is the state there and no later output is produced.
    #[test]
    fn terminal_event_stops_inside_a_step() {
        for method in METHODS {
            let (s, hits) = run(method, wave(Direction::Rising, true));
            assert_eq!(hits.len(), 1, "{method:?}: {hits:?}");
            let t = hits[0].t;
            assert!((t - 0.4).abs() < 1e-10, "{method:?}: {t}");
            assert_eq!(s.stopped_at, Some(t));
            assert_eq!(s.t, vec![t]);
            assert!((s.last()[0] - 0.4).abs() < 1e-10);
        }
    }
}
