//! What a [`Plant`] looks like: the drawing of its `[visual]` section (or the default
//! drawing of a model without one), with the drawn points' positions and the frames'
//! orientations from the model's `point_positions` and `frame_orientations` (generated code
//! or the interpreter) at the current parameters.

use super::Plant;
use pydy_codegen::model::{self, View};
use pydy_runtime::viz::{FrameGeometry, SceneGeometry, Shape, ShapeKind, ViewPlane, Visual};

impl Plant {
    /// The scene the GIF, the HTML viewer and the report draw (module docs).
    pub fn scene(&self) -> impl SceneGeometry + '_ {
        let sys = self.system();
        let v = self.model.visual();
        let view = v.view.map(|w| match w {
            View::Xy => ViewPlane::Xy,
            View::Xz => ViewPlane::Xz,
            View::Yz => ViewPlane::Yz,
        });
        let visual = Visual {
            points: sys.visual_points(),
            chains: v.chains,
            boxes: v.boxes,
            view,
            frames: sys.visual_frames(),
            shapes: v.shapes.iter().map(shape).collect(),
            camera: v.camera,
        };
        let (nq, p) = (sys.nq(), self.model.parameters());
        let (np, nf) = (visual.points.len(), visual.frames.len());
        FrameGeometry {
            visual,
            nq: Some(nq),
            state: move |x: &[f64], pos: &mut [[f64; 3]], rot: &mut [[f64; 9]]| {
                // Once per drawn frame, not per integration step: a small allocation is fine.
                let mut buf = vec![0.0; 3 * np];
                sys.point_positions(&x[..nq], &p, &mut buf);
                for (k, o) in pos.iter_mut().enumerate() {
                    *o = [buf[3 * k], buf[3 * k + 1], buf[3 * k + 2]];
                }
                if nf > 0 {
                    let mut buf = vec![0.0; 9 * nf];
                    sys.frame_orientations(&x[..nq], &p, &mut buf);
                    for (k, o) in rot.iter_mut().enumerate() {
                        o.copy_from_slice(&buf[9 * k..9 * k + 9]);
                    }
                }
            },
        }
    }
}

/// A model file's shape as the runtime draws it.
fn shape(s: &model::Shape) -> Shape {
    use model::ShapeKind as K;
    let kind = match s.kind {
        K::Sphere { radius } => ShapeKind::Sphere { radius },
        K::Cylinder { radius, length } => ShapeKind::Cylinder { radius, length },
        K::Cone { radius, length } => ShapeKind::Cone { radius, length },
        K::Box {
            width,
            height,
            depth,
        } => ShapeKind::Box {
            width,
            height,
            depth,
        },
        K::Torus {
            radius,
            tube_radius,
        } => ShapeKind::Torus {
            radius,
            tube_radius,
        },
        K::Plane { length, width } => ShapeKind::Plane { length, width },
    };
    Shape {
        kind,
        point: s.point,
        frame: s.frame,
        color: s.color,
        offset: s.offset,
        rotation: s.rotation,
    }
}
