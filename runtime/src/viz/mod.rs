//! Visualization of trajectories: state plots, scene animation and a self-contained HTML viewer.
//!
//! Everything here reads a [`Trajectory`](crate::Trajectory) and writes files:
//!
//! | module | output |
//! | --- | --- |
//! | [`plot`] | generalized coordinates and speeds against time, two panels, SVG or PNG |
//! | [`scene`] | 2D scene description (a cart and a chain of links with bobs) per frame |
//! | [`animate`] | the scene as an animated GIF at 30 frames per second of simulated time, or one PNG frame |
//! | [`html`] | one HTML page (inline JS and data, no network) that plays the scene and shows the plots |
//! | [`io`] | CSV and JSON writers for trajectories |
//!
//! Drawing uses [plotters] with no system libraries: the DejaVu Sans font is embedded in the
//! binary and registered on first use ([`register_fonts`]). The drawing modules are behind the
//! cargo feature `viz` (on by default); [`scene`], [`io`] and [`VizError`] are always available.
//!
//! Files are never left half written: each is written to a temporary file in the same directory
//! and renamed into place (see [`write_atomically`]).
//!
//! [plotters]: https://docs.rs/plotters

mod error;
pub mod io;
pub mod scene;

#[cfg(feature = "viz")]
pub mod animate;
#[cfg(feature = "viz")]
mod font;
#[cfg(feature = "viz")]
pub mod html;
#[cfg(feature = "viz")]
pub mod plot;

pub use error::{VizError, write_atomically};
#[cfg(feature = "viz")]
pub use font::register_fonts;
pub use scene::{Bounds, CartPendulumScene, Scene, SceneFrame, SceneGeometry, SceneStyle};
