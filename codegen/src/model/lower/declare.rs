//! The declared names of a document: every parameter, input, coordinate, speed,
//! expression, frame and point, each checked (identifier, reserved, duplicate in any
//! namespace) where it is declared.

use super::*;

/// Declare `name` as `sym`, refusing bad identifiers, reserved words and duplicates.
fn declare(
    src: &Src<'_>,
    names: &mut Names,
    name: &Spanned<String>,
    sym: Sym,
) -> Result<(), ModelError> {
    let n = name.get_ref();
    let span = name.span();
    if let Some(p) = name_problem(n) {
        return Err(src.at(
            &span,
            ModelErrorKind::Identifier,
            format!("{} ({}) {p}", quote(n), sym.what()),
        ));
    }
    if RESERVED.contains(&n.as_str()) {
        return Err(src.at(
            &span,
            ModelErrorKind::Name,
            format!(
                "{} cannot be declared as {}: it is reserved (the time t, pi and the \
                 functions of expressions)",
                quote(n),
                sym.what()
            ),
        ));
    }
    if let Some((old, at)) = names.get(n) {
        let (line, col) = crate::model::error::line_column(src.text, at.start);
        return Err(src.at(
            &span,
            ModelErrorKind::Name,
            format!(
                "{} is declared twice: as {} here and as {} at {line}:{col}",
                quote(n),
                sym.what(),
                old.what()
            ),
        ));
    }
    names.insert(n.clone(), (sym, span));
    Ok(())
}

/// The name of the inertial frame and of the origin, with the spans to blame.
pub(crate) fn frame_and_origin(doc: &Doc) -> (Spanned<String>, Spanned<String>) {
    let at = doc.name.span();
    let frame = doc
        .inertial_frame
        .clone()
        .unwrap_or_else(|| Spanned::new(at.clone(), "N".into()));
    let origin = doc
        .origin
        .clone()
        .unwrap_or_else(|| Spanned::new(at, "O".into()));
    (frame, origin)
}

/// Every declared name (the first pass: later sections may use names declared anywhere).
pub(crate) fn declare_all(src: &Src<'_>, doc: &Doc) -> Result<Names, ModelError> {
    let mut names = Names::new();
    if let Some(p) = &doc.parameters {
        for (i, (k, _)) in p.get_ref().0.iter().enumerate() {
            declare(src, &mut names, k, Sym::Param(i))?;
        }
    }
    if let Some(p) = &doc.inputs {
        for (i, (k, _)) in p.get_ref().0.iter().enumerate() {
            declare(src, &mut names, k, Sym::Input(i))?;
        }
    }
    let c = doc.coordinates.get_ref();
    for (i, k) in c.independent.iter().chain(&c.dependent).enumerate() {
        declare(src, &mut names, k, Sym::Coord(i))?;
    }
    let s = doc.speeds.get_ref();
    for (i, k) in s.independent.iter().chain(&s.dependent).enumerate() {
        declare(src, &mut names, k, Sym::Speed(i))?;
    }
    if let Some(e) = &doc.expressions {
        for (i, (k, _)) in e.get_ref().0.iter().enumerate() {
            declare(src, &mut names, k, Sym::Expr(i))?;
        }
    }
    let (frame, origin) = frame_and_origin(doc);
    declare(src, &mut names, &frame, Sym::Frame(0))?;
    for (i, f) in doc.frames.iter().enumerate() {
        declare(src, &mut names, &f.get_ref().name, Sym::Frame(i + 1))?;
    }
    declare(src, &mut names, &origin, Sym::Point(0))?;
    for (i, p) in doc.points.iter().enumerate() {
        declare(src, &mut names, &p.get_ref().name, Sym::Point(i + 1))?;
    }
    Ok(names)
}

/// A body's frame or point; [`super::joints::expand`] gives every body its own before
/// lowering, so a missing one is a document that skipped the expansion.
pub(super) fn own<'d>(
    v: &'d Option<Spanned<String>>,
    body: &Spanned<String>,
) -> Result<&'d Spanned<String>, ModelError> {
    v.as_ref().ok_or_else(|| {
        ModelError::whole_file(
            body.get_ref(),
            ModelErrorKind::Schema,
            "a body without its frame or point reached the lowering unexpanded",
        )
    })
}
