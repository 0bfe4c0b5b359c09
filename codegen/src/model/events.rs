//! `[[events]]`: named scalar functions of `t`, `q`, `u`, `r` and the parameters whose zero
//! crossings a simulation locates (the runtime's `sim::events`), and `simulate --stop-when`'s
//! expression, which is one more terminal event.
//!
//! ```toml
//! [[events]]
//! name = "upright"          # a plain identifier, unique among the events
//! expression = "q"          # scalar; t, q, u, r, parameters, frames' and points' geometry
//! direction = "falling"     # rising (− to +), falling (+ to −) or both (the default)
//! terminal = true           # stop the run there; false (the default) records it
//! ```
//!
//! The expressions are read with the model (every error located) and compiled, one IR
//! program each, by [`Model::event_programs`]: no parsing during a run. They may not use
//! `q'` (nor velocities that need it): an event is a function of the state.

use super::api::Model;
use super::error::{ModelError, ModelErrorKind, quote};
use super::lower::build_with;
use super::schema::{Doc, Expr};
use super::source::Src;
use crate::expr::{Context, ExprId, Node};
use crate::ident::name_problem as identifier_problem;
use crate::ir::{self, Lowering, Output, Program, Signature};
use serde::{Deserialize, Serialize};
use toml::Spanned;

/// One `[[events]]` entry as written.
#[derive(Deserialize, Serialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub(crate) struct EventDecl {
    pub name: Spanned<String>,
    pub expression: Expr,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub direction: Option<Spanned<String>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub terminal: Option<Spanned<bool>>,
}

/// Which sign changes of an event's expression count.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EventDirection {
    /// From negative to positive.
    Rising,
    /// From positive to negative.
    Falling,
    /// Either.
    Both,
}

impl EventDirection {
    /// The spelling in model files.
    pub fn name(self) -> &'static str {
        match self {
            EventDirection::Rising => "rising",
            EventDirection::Falling => "falling",
            EventDirection::Both => "both",
        }
    }
}

/// A validated event.
#[derive(Clone, Debug, PartialEq)]
pub struct EventSpec {
    /// Its name.
    pub name: String,
    /// The expression's text.
    pub expression: String,
    /// Which crossings count.
    pub direction: EventDirection,
    /// Stop the run at the first crossing.
    pub terminal: bool,
}

/// An event from outside the model file (`simulate --stop-when`), always terminal.
#[derive(Clone, Debug, PartialEq)]
pub struct ExtraEvent {
    /// The event's name in the output (`stop_when`).
    pub name: String,
    /// Where the expression comes from, in messages (`--stop-when`).
    pub label: String,
    /// The expression.
    pub expression: String,
    /// Which crossings count.
    pub direction: EventDirection,
}

/// The names, directions and flags of `[[events]]` (the expressions are checked by
/// [`super::lower::build`]).
pub(crate) fn check(src: &Src<'_>, doc: &Doc) -> Result<Vec<EventSpec>, ModelError> {
    let mut out: Vec<EventSpec> = Vec::new();
    for (i, ev) in doc.events.iter().enumerate() {
        let ev = ev.get_ref();
        let name = ev.name.get_ref();
        if let Some(p) = identifier_problem(name) {
            return Err(src.at(
                &ev.name.span(),
                ModelErrorKind::Identifier,
                format!("events[{i}] name {} {p}", quote(name)),
            ));
        }
        if out.iter().any(|e| &e.name == name) {
            return Err(src.at(
                &ev.name.span(),
                ModelErrorKind::Name,
                format!("events[{i}]: the event {} is declared twice", quote(name)),
            ));
        }
        let direction = match ev.direction.as_ref().map(|d| (d, d.get_ref().as_str())) {
            None | Some((_, "both")) => EventDirection::Both,
            Some((_, "rising")) => EventDirection::Rising,
            Some((_, "falling")) => EventDirection::Falling,
            Some((d, other)) => {
                return Err(src.at(
                    &d.span(),
                    ModelErrorKind::Value,
                    format!(
                        "events[{i}] {} direction {} must be \"rising\", \"falling\" or \"both\"",
                        quote(name),
                        quote(other)
                    ),
                ));
            }
        };
        out.push(EventSpec {
            name: name.clone(),
            expression: ev.expression.get_ref().clone(),
            direction,
            terminal: ev.terminal.as_ref().is_some_and(|t| *t.get_ref()),
        });
    }
    Ok(out)
}

/// Refuses an event expression that uses a coordinate rate (`q'`, directly or through a
/// velocity derived from positions).
pub(crate) fn check_state_function(
    ctx: &Context,
    src: &Src<'_>,
    e: &Expr,
    what: &str,
    id: ExprId,
) -> Result<(), ModelError> {
    let rate = ctx
        .topo_order(&[id])
        .into_iter()
        .any(|n| matches!(ctx.node(n), Node::Dyn { order, .. } if *order > 0));
    if rate {
        return Err(src.in_expr(
            e,
            0,
            ModelErrorKind::Type,
            format!(
                "{what}: {} uses a coordinate rate (q', or a velocity that needs one); an event \
                 is a function of t, the coordinates, speeds, inputs and parameters",
                quote(e.get_ref())
            ),
        ));
    }
    Ok(())
}

impl Model {
    /// The model's `[[events]]`, in file order.
    pub fn events(&self) -> Vec<EventSpec> {
        let src = Src {
            path: &self.path,
            text: &self.text,
        };
        check(&src, &self.doc).expect("checked when the model was read")
    }

    /// One IR program per event (the model's, then `extra`), each with one 1 × 1 output
    /// `g(t, q, u, r, p)`, optimized, for [`ir::interpret_into`] with `v` empty. An error in an
    /// `extra` expression is located in it (`--stop-when:1:COLUMN: …`).
    pub fn event_programs(&self, extra: &[ExtraEvent]) -> Result<Vec<Program>, ModelError> {
        let src = Src {
            path: &self.path,
            text: &self.text,
        };
        // An extra expression is read as the quoted string `"…"` of a text of its own.
        let texts: Vec<String> = extra
            .iter()
            .map(|e| format!("\"{}\"", e.expression))
            .collect();
        let extras: Vec<(Src<'_>, Expr, String)> = extra
            .iter()
            .zip(&texts)
            .map(|(e, text)| {
                let s = Src {
                    path: &e.label,
                    text,
                };
                (
                    s,
                    Spanned::new(0..text.len(), e.expression.clone()),
                    e.label.clone(),
                )
            })
            .collect();
        let mut ctx = Context::new();
        let b = build_with(
            &mut ctx,
            src,
            &self.doc,
            self.rates_consistent.into(),
            &extras,
        )
        .map_err(|mut err| {
            if extra.iter().any(|e| e.label == err.path) && err.column > 1 {
                err.column -= 1; // the opening quote added above
            }
            err
        })?;
        let sig = Signature::new(&b.q, &b.u, &b.inputs, &b.params, &[]);
        let mut names: Vec<String> = self.events().into_iter().map(|e| e.name).collect();
        names.extend(extra.iter().map(|e| e.name.clone()));
        let mut out = Vec::with_capacity(b.events.len());
        for (&e, name) in b.events.iter().zip(&names) {
            let mut l = Lowering::new(&ctx, &sig);
            let v = l.expr(e, name).map_err(|err| {
                ModelError::whole_file(
                    &self.path,
                    ModelErrorKind::Value,
                    format!("event {}: {err}", quote(name)),
                )
            })?;
            let p = l.finish(vec![Output {
                name: name.clone(),
                rows: 1,
                cols: 1,
                data: vec![v],
            }]);
            out.push(ir::optimize(p).0);
        }
        Ok(out)
    }
}
