//! Declarations sorted so that each follows the frames (or points) it uses: with joints a
//! file's frames and points may refer to the ones the joints make, and the reverse. The
//! sort is stable: of the declarations whose dependencies are all placed, the first in the
//! original order goes next, so an already ordered list is unchanged; what cannot be placed
//! (a cycle) keeps its order, and the validator reports the use before declaration.

use super::text::refs;
use crate::model::schema::{FrameDecl, PointDecl};
use std::collections::HashSet;
use toml::Spanned;

fn sort<T>(
    items: Vec<Spanned<T>>,
    name: impl Fn(&T) -> String,
    deps: impl Fn(&T) -> Vec<String>,
) -> Vec<Spanned<T>> {
    let names: HashSet<String> = items.iter().map(|i| name(i.get_ref())).collect();
    let deps: Vec<Vec<String>> = items
        .iter()
        .map(|i| {
            let own = name(i.get_ref());
            deps(i.get_ref())
                .into_iter()
                .filter(|d| names.contains(d) && *d != own)
                .collect()
        })
        .collect();
    let mut placed: HashSet<String> = HashSet::new();
    let mut left: Vec<Option<Spanned<T>>> = items.into_iter().map(Some).collect();
    let mut out = Vec::with_capacity(left.len());
    loop {
        let next = left
            .iter()
            .enumerate()
            .position(|(k, it)| it.is_some() && deps[k].iter().all(|d| placed.contains(d)));
        let k = match next {
            Some(k) => k,
            None => match left.iter().position(Option::is_some) {
                Some(k) => k,
                None => break,
            },
        };
        if let Some(it) = left[k].take() {
            placed.insert(name(it.get_ref()));
            out.push(it);
        }
    }
    out
}

fn texts<'a>(items: impl IntoIterator<Item = &'a Option<Spanned<String>>>) -> Vec<String> {
    items
        .into_iter()
        .flatten()
        .flat_map(|e| refs(e.get_ref()))
        .collect()
}

/// Frames, each after its parent and the frames its expressions use.
pub(crate) fn frames(items: Vec<Spanned<FrameDecl>>) -> Vec<Spanned<FrameDecl>> {
    sort(
        items,
        |f| f.name.get_ref().clone(),
        |f| {
            let mut d: Vec<String> = [&f.parent, &f.ang_vel_in]
                .into_iter()
                .flatten()
                .map(|s| s.get_ref().clone())
                .collect();
            d.extend(texts([&f.axis, &f.angle, &f.ang_vel]));
            for a in f.angles.iter().flat_map(|a| a.get_ref()) {
                d.extend(refs(a.get_ref()));
            }
            d
        },
    )
}

/// Points, each after its origin and the points its expressions use.
pub(crate) fn points(items: Vec<Spanned<PointDecl>>) -> Vec<Spanned<PointDecl>> {
    sort(
        items,
        |p| p.name.get_ref().clone(),
        |p| {
            let mut d: Vec<String> = p.origin.iter().map(|s| s.get_ref().clone()).collect();
            d.extend(
                p.v2pt
                    .iter()
                    .flat_map(|v| v.get_ref().iter().map(|s| s.get_ref().clone())),
            );
            d.extend(texts([&p.pos, &p.vel]));
            d
        },
    )
}
