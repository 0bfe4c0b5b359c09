//! Resource limits applied while reading a model: its size (coordinates, bodies), which
//! derivation time and memory grow with quickly, and the size a `[system]` shorthand may
//! expand to (in the shorthand's own unit; each shorthand has its default).

use super::error::{ModelError, ModelErrorKind};
use super::schema::Doc;
use super::source::Src;

/// Default limit on the number of coordinates (and of speeds) of a model.
pub const DEFAULT_MAX_COORDINATES: usize = 2000;

/// Default limit on the number of bodies and particles of a model.
pub const DEFAULT_MAX_BODIES: usize = 2000;

/// Resource limits applied while reading a model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    /// Largest number of coordinates, and of speeds.
    pub max_coordinates: usize,
    /// Largest number of bodies and particles together.
    pub max_bodies: usize,
    /// Largest size of a `[system]` shorthand, in its own unit (`--max-links` for the
    /// seed's links); `None`: the shorthand's default.
    pub shorthand_size: Option<usize>,
}

impl Default for Limits {
    fn default() -> Limits {
        Limits {
            max_coordinates: DEFAULT_MAX_COORDINATES,
            max_bodies: DEFAULT_MAX_BODIES,
            shorthand_size: None,
        }
    }
}

impl Limits {
    /// The document's size against these limits (after joints are expanded).
    pub(crate) fn check(&self, src: &Src<'_>, doc: &Doc) -> Result<(), ModelError> {
        let (c, s) = (doc.coordinates.get_ref(), doc.speeds.get_ref());
        for (what, n, span) in [
            (
                "coordinates",
                c.independent.len() + c.dependent.len(),
                doc.coordinates.span(),
            ),
            (
                "speeds",
                s.independent.len() + s.dependent.len(),
                doc.speeds.span(),
            ),
        ] {
            if n > self.max_coordinates {
                return Err(src.at(
                    &span,
                    ModelErrorKind::Limit,
                    format!(
                        "{n} {what} are above the limit of {} (derivation time and memory grow \
                         quickly with the model's size; Limits::max_coordinates)",
                        self.max_coordinates
                    ),
                ));
            }
        }
        let bodies = doc.bodies.len() + doc.particles.len();
        if bodies > self.max_bodies {
            return Err(src.at(
                &doc.name.span(),
                ModelErrorKind::Limit,
                format!(
                    "{bodies} bodies and particles are above the limit of {} (derivation time \
                     and memory grow quickly with the model's size; Limits::max_bodies)",
                    self.max_bodies
                ),
            ));
        }
        Ok(())
    }
}
