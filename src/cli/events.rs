//! `simulate`'s events: `--stop-when EXPR` as one more terminal event, and the crossings in
//! the CSV output (the JSON is [`pydy::plant::json::events`]).

use pydy::{EventDirection, EventHit, ExtraEvent, ModelError, Trajectory};
use std::io::Write;

/// `--stop-when`'s event: `A < B` stops when `A − B` falls through 0, `A > B` when it
/// rises through 0, and a plain expression when it crosses 0 either way. The comparison is
/// read as the expression `(A)-(B)`; [`StopWhen::relocate`] maps a message's column back
/// to the text as given.
pub(super) struct StopWhen {
    /// The event.
    pub event: ExtraEvent,
    /// Length of `A` in a comparison.
    split: Option<usize>,
}

impl StopWhen {
    /// Reads `--stop-when TEXT`.
    pub(super) fn new(text: &str) -> StopWhen {
        let split = |op: char| {
            text.split_once(op)
                .map(|(a, b)| (format!("({a})-({b})"), a.len()))
        };
        let (expression, direction, split) = if let Some((e, n)) = split('<') {
            (e, EventDirection::Falling, Some(n))
        } else if let Some((e, n)) = split('>') {
            (e, EventDirection::Rising, Some(n))
        } else {
            (text.to_string(), EventDirection::Both, None)
        };
        StopWhen {
            event: ExtraEvent {
                name: "stop_when".into(),
                label: "--stop-when".into(),
                expression,
                direction,
            },
            split,
        }
    }

    /// A message about `(A)-(B)` with its column moved to the same place in `A < B`.
    pub(super) fn relocate(&self, mut e: ModelError) -> ModelError {
        if let (Some(n), true) = (self.split, e.path == self.event.label && e.column > 0) {
            let i = e.column - 1; // 0-based in "(A)-(B)"
            // "(" A ")-(" B ")": A from 1, B from n + 4; the parentheses of B map to its start.
            let j = match i {
                0 => 0,
                i if i <= n => i - 1,
                i if i <= n + 2 => n,
                i => (i.max(n + 4)) - 3,
            };
            e.column = j + 1;
        }
        e
    }
}

/// The trajectory's CSV with the crossings among its rows: a last column `event`, empty on
/// the output rows and naming the event on its row (in time order; an event row comes after
/// an output row of the same time).
pub(super) fn csv_with_events(
    traj: &Trajectory,
    hits: &[EventHit],
    mut w: impl Write,
) -> std::io::Result<()> {
    write!(w, "t")?;
    for name in &traj.names {
        write!(w, ",{name}")?;
    }
    writeln!(w, ",event")?;
    let mut k = 0;
    // An event row holds the state only: columns beyond it (the model's outputs) are empty.
    let width = traj.names.len();
    let row = |w: &mut dyn Write, t: f64, x: &[f64], name: &str| -> std::io::Result<()> {
        write!(w, "{t}")?;
        for v in x {
            write!(w, ",{v}")?;
        }
        for _ in x.len()..width {
            write!(w, ",")?;
        }
        writeln!(w, ",{name}")
    };
    for (t, x) in traj.t.iter().zip(&traj.x) {
        while k < hits.len() && hits[k].t < *t {
            row(&mut w, hits[k].t, &hits[k].state, &hits[k].name)?;
            k += 1;
        }
        row(&mut w, *t, x, "")?;
    }
    for h in &hits[k..] {
        row(&mut w, h.t, &h.state, &h.name)?;
    }
    Ok(())
}
