//! Visualization of trajectories: state plots, scene animation and a self-contained HTML viewer.
//!
//! Everything here reads a [`Trajectory`](crate::Trajectory) and writes files:
//!
//! | module | output |
//! | --- | --- |
//! | [`plot`] | generalized coordinates and speeds against time, two panels, SVG or PNG |
//! | [`visual`] | what a model draws: named points, chains and boxes through them, shapes on frames, a view plane |
//! | [`mesh`] | the shapes as triangle meshes |
//! | [`scene`] | the points' 3D positions per frame, and their projection onto the picture |
//! | [`animate`] | the scene as an animated GIF at 30 frames per second of simulated time, or one PNG frame |
//! | [`html`] | one HTML page (inline JS and data, no network) that plays the scene in 3D (drag to rotate) and shows the plots |
//! | [`io`] | CSV and JSON writers for trajectories |
//!
//! Drawing uses [plotters] with no system libraries: the DejaVu Sans font is embedded in the
//! binary and registered on first use ([`register_fonts`]). The drawing modules are behind the
//! cargo feature `viz` (on by default); [`visual`], [`scene`], [`io`] and [`VizError`] are
//! always available.
//!
//! Files are never left half written: each is written to a temporary file in the same directory
//! and renamed into place (see [`write_atomically`]).
//!
//! ```no_run
//! # fn main() -> Result<(), pydy_runtime::viz::VizError> {
//! use pydy_runtime::Trajectory;
//! use pydy_runtime::viz::{PointGeometry, Visual, animate, html, plot};
//!
//! // A simple pendulum swinging in the x-z plane (x = [q, u]), a bob P at length 0.5 from O.
//! let traj = Trajectory {
//!     names: ["q", "u"].map(String::from).to_vec(),
//!     nq: 1,
//!     t: vec![0.0, 1.0],
//!     x: vec![vec![0.3, 0.0], vec![-0.3, 0.0]],
//! };
//! let visual = Visual::from_names(&["O", "P"], &[vec!["O", "P"]], &[], Some("xz"))?;
//! let geometry = PointGeometry {
//!     visual,
//!     positions: |x: &[f64], out: &mut [[f64; 3]]| {
//!         out[0] = [0.0; 3];
//!         out[1] = [0.5 * x[0].sin(), 0.0, -0.5 * x[0].cos()];
//!     },
//!     nq: Some(1),
//! };
//! plot::write_state_plot("states.svg", &traj, &plot::PlotOptions::default())?;
//! let frames = animate::write_trajectory_gif("motion.gif", &traj, &geometry, &Default::default())?;
//! assert_eq!(frames, 31); // 30 frames per second of simulated time, plus the final state
//! let scene = animate::animation_scene(&traj, &geometry, 30.0)?;
//! animate::write_frame_png("last.png", &scene, scene.frames.len() - 1, &Default::default())?;
//! html::write_html("viewer.html", &traj, &geometry, &html::HtmlOptions::default())?;
//! traj.write_csv_file("trajectory.csv")?;
//! # Ok(()) }
//! ```
//!
//! [plotters]: https://docs.rs/plotters

mod error;
pub mod io;
pub mod mesh;
pub mod scene;
pub mod visual;

#[cfg(feature = "viz")]
pub mod animate;
#[cfg(feature = "viz")]
mod encode;
#[cfg(feature = "viz")]
mod font;
#[cfg(feature = "viz")]
pub mod html;
#[cfg(feature = "viz")]
mod lzw;
#[cfg(feature = "viz")]
pub mod plot;
#[cfg(feature = "viz")]
mod raster;
#[cfg(feature = "viz")]
mod render;
#[cfg(feature = "viz")]
pub mod series_plot;
#[cfg(feature = "viz")]
pub mod sweep_plot;

pub use error::{VizError, write_atomically};
#[cfg(feature = "viz")]
pub use font::register_fonts;
pub use scene::{
    Bounds, FrameGeometry, PointGeometry, Projection, Scene, SceneFrame, SceneGeometry, SceneStyle,
};
pub use visual::{Shape, ShapeKind, ViewPlane, Visual};
