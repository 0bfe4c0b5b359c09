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
//! ```no_run
//! # fn main() -> Result<(), pydy_runtime::viz::VizError> {
//! use pydy_runtime::Trajectory;
//! use pydy_runtime::viz::{CartPendulumScene, animate, html, plot};
//!
//! // A trajectory of the 2-link cart pendulum (x = [q0, q1, q2, u0, u1, u2]).
//! let traj = Trajectory {
//!     names: ["q0", "q1", "q2", "u0", "u1", "u2"].map(String::from).to_vec(),
//!     nq: 3,
//!     t: vec![0.0, 1.0],
//!     x: vec![vec![0.0, 1.6, 1.5, 0.0, 0.0, 0.0], vec![0.1, 1.5, 1.7, 0.0, 0.0, 0.0]],
//! };
//! let geometry = CartPendulumScene::new(&[0.2, 0.2]); // link lengths l0, l1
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
pub mod scene;

#[cfg(feature = "viz")]
pub mod animate;
#[cfg(feature = "viz")]
mod font;
#[cfg(feature = "viz")]
pub mod html;
#[cfg(feature = "viz")]
pub mod plot;
#[cfg(feature = "viz")]
pub mod sweep_plot;

pub use error::{VizError, write_atomically};
#[cfg(feature = "viz")]
pub use font::register_fonts;
pub use scene::{Bounds, CartPendulumScene, Scene, SceneFrame, SceneGeometry, SceneStyle};
