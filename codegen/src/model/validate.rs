//! The one validator of general documents: of files, of shorthands' documents and of
//! models built in code alike (see the module docs of [`super`] for the stages).

use super::ang_vel::{ModelWarning, check_rates};
use super::derive::drawn_positions;
use super::error::{ModelError, ModelErrorKind, quote};
use super::expressions::{Defs, read as read_expressions};
use super::lower::{Names, build, declare_all};
use super::param_values::{check_masses, operating_point, starts};
use super::schema::Doc;
use super::sections::{self, Constants};
use super::source::Src;
use super::visual::VisualParts;
use super::{Controller, Simulation, identifier_problem};
use crate::expr::Context;
use crate::mechanics::PointId;
use toml::Spanned;

/// What [`validate_doc`] finds in a valid document.
pub(super) struct Validated {
    pub names: Names,
    pub defs: Defs,
    pub controller: Controller,
    pub simulation: Simulation,
    pub visual: VisualParts,
    pub warnings: Vec<ModelWarning>,
    pub rates_consistent: bool,
}

/// Everything checked about a general document at parameter values `values`: the
/// validator of files and of models built in code alike.
pub(super) fn validate_doc(
    src: &Src<'_>,
    doc: &Doc,
    values: &[f64],
) -> Result<Validated, ModelError> {
    let name = doc.name.get_ref();
    if let Some(p) = identifier_problem(name) {
        return Err(src.at(
            &doc.name.span(),
            ModelErrorKind::Identifier,
            format!(
                "name {} {p}; the name must be a plain Rust identifier such as \"rolling_disc\"",
                quote(name)
            ),
        ));
    }
    for table in [&doc.parameters, &doc.inputs].into_iter().flatten() {
        for (k, v) in &table.get_ref().0 {
            if !v.get_ref().is_finite() {
                return Err(src.at(
                    &v.span(),
                    ModelErrorKind::Value,
                    format!("{} = {} must be finite", k.get_ref(), v.get_ref()),
                ));
            }
        }
    }
    let names = declare_all(src, doc)?;
    super::events::check(src, doc)?;
    let defs = read_expressions(src, doc, &names)?;
    let c = Constants {
        src: *src,
        names: &names,
        values,
        defs: &defs,
    };
    check_masses(&c, doc)?;
    let mut ctx = Context::new();
    let mut b = build(&mut ctx, *src, doc, false.into())?;
    super::check::check(&mut ctx, src, doc, &b, values)?;
    let frame_names: Vec<String> = doc
        .frames
        .iter()
        .map(|f| f.get_ref().name.get_ref().clone())
        .collect();
    let (warnings, rates_consistent) = check_rates(&mut ctx, src, &mut b, &frame_names, values);
    super::drive::check(&mut ctx, *src, doc, &b, &names)?;
    let nx = b.q.len() + b.u.len();
    let state_names: Vec<(String, bool)> = {
        let (c, s) = (doc.coordinates.get_ref(), doc.speeds.get_ref());
        let ind = |l: &Vec<Spanned<String>>, yes: bool| {
            l.iter()
                .map(move |n| (n.get_ref().clone(), yes))
                .collect::<Vec<_>>()
        };
        [
            ind(&c.independent, true),
            ind(&c.dependent, false),
            ind(&s.independent, true),
            ind(&s.dependent, false),
        ]
        .concat()
    };
    debug_assert_eq!(state_names.len(), nx);
    let controller =
        sections::controller(src, doc.controller.as_ref(), &state_names, b.inputs.len())?;
    let sim = doc.simulation.as_ref().map(|s| s.get_ref());
    let (t_end, points) = sections::simulation_times(
        src,
        sim.and_then(|s| s.t_end.as_ref()),
        sim.and_then(|s| s.points.as_ref()),
    )?;
    let simulation = Simulation { t_end, points };
    let op = operating_point(&c, doc)?;
    starts(&c, doc, &op, &simulation)?;
    let visual = super::visual::resolve(src, doc, &names, &mut ctx, &mut b)?;
    if !visual.default {
        let ids: Vec<PointId> = visual
            .points
            .iter()
            .filter_map(|n| b.point_names.iter().find(|p| p.0 == *n).map(|p| p.1))
            .collect();
        let candidates: Vec<PointId> = b.point_names.iter().map(|p| p.1).collect();
        if drawn_positions(&mut ctx, &mut b.world, b.inertial, &candidates, &ids).is_none() {
            let span = doc.visual.as_ref().map_or(doc.name.span(), |v| v.span());
            return Err(src.at(
                &span,
                ModelErrorKind::Value,
                "visual: the drawn points have no positions from the origin (nor from one \
                 common point); give them origin + pos",
            ));
        }
        super::visual::shapes_at(&c, doc, &visual)?;
    }
    Ok(Validated {
        names,
        defs,
        controller,
        simulation,
        visual,
        warnings,
        rates_consistent,
    })
}
