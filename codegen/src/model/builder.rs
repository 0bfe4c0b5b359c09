//! Joint models built in Rust, shaped like SymPy's `System` (issue 19):
//!
//! ```
//! use pydy_codegen::model::builder::{Actuator, Joint, SystemBuilder};
//! let mut s = SystemBuilder::from_newtonian("cart_pendulum", "rail_frame", "rail_masscenter");
//! s.parameter("l", 0.5).parameter("mc", 1.0).parameter("mp", 0.3).parameter("k", 0.2);
//! s.input("F", 0.0);
//! s.rigid_body("cart", "mc", &[]);           // RigidBody('cart', mass=mc), no inertia
//! s.particle("bob", "mp");                   // Particle('bob', mass=mp)
//! s.add_joints([
//!     Joint::prismatic("slider", "rail_frame", "cart").coordinates(&["qc"]).speeds(&["uc"])
//!         .joint_axis("rail_frame.x"),
//!     Joint::pin("pin", "cart", "bob").coordinates(&["qp"]).speeds(&["up"])
//!         .joint_axis("cart_frame.z").child_interframe("bob_frame").child_point("l*bob_frame.y"),
//! ]);
//! s.add_force("cart_masscenter", "F*rail_frame.x");
//! s.add_actuators([Actuator::torque("k*qp", "cart_frame.z", "bob_frame").reaction_frame("cart")]);
//! let model = s.build()?;                     // validated, as a file would be
//! assert_eq!(model.coordinate_names(), ["qc", "qp"]);
//! # Ok::<(), pydy_codegen::model::ModelError>(())
//! ```
//!
//! The builder writes the model file (`[[joints]]`, `[[actuators]]`, …, the names SymPy's
//! arguments have) and reads it with [`Model::from_str`], so a model built in code has
//! exactly a file's meaning and checks (errors name `NAME.toml` and the line of the
//! written file, [`SystemBuilder::to_toml_string`]).

use super::{Model, ModelError};
use toml::{Table, Value};

fn s(v: &str) -> Value {
    Value::String(v.to_string())
}

fn list(v: &[&str]) -> Value {
    Value::Array(v.iter().map(|x| s(x)).collect())
}

/// One joint (`PinJoint(name, parent, child, …)` and its kin): built by its type's
/// constructor, then SymPy's keyword arguments as methods.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint(Table);

impl Joint {
    fn new(kind: &str, name: &str, parent: &str, child: &str) -> Joint {
        let mut t = Table::new();
        t.insert("type".into(), s(kind));
        t.insert("name".into(), s(name));
        t.insert("parent".into(), s(parent));
        t.insert("child".into(), s(child));
        Joint(t)
    }
    /// `PinJoint`.
    pub fn pin(name: &str, parent: &str, child: &str) -> Joint {
        Joint::new("PinJoint", name, parent, child)
    }
    /// `PrismaticJoint`.
    pub fn prismatic(name: &str, parent: &str, child: &str) -> Joint {
        Joint::new("PrismaticJoint", name, parent, child)
    }
    /// `CylindricalJoint` (coordinates: rotation, translation).
    pub fn cylindrical(name: &str, parent: &str, child: &str) -> Joint {
        Joint::new("CylindricalJoint", name, parent, child)
    }
    /// `PlanarJoint` (coordinates: rotation, then the two planar ones).
    pub fn planar(name: &str, parent: &str, child: &str) -> Joint {
        Joint::new("PlanarJoint", name, parent, child)
    }
    /// `SphericalJoint`.
    pub fn spherical(name: &str, parent: &str, child: &str) -> Joint {
        Joint::new("SphericalJoint", name, parent, child)
    }
    /// `WeldJoint`.
    pub fn weld(name: &str, parent: &str, child: &str) -> Joint {
        Joint::new("WeldJoint", name, parent, child)
    }
    fn set(mut self, key: &str, v: Value) -> Joint {
        self.0.insert(key.into(), v);
        self
    }
    /// `coordinates=`.
    pub fn coordinates(self, names: &[&str]) -> Joint {
        self.set("coordinates", list(names))
    }
    /// `speeds=`.
    pub fn speeds(self, names: &[&str]) -> Joint {
        self.set("speeds", list(names))
    }
    /// `joint_axis=` (a vector expression).
    pub fn joint_axis(self, v: &str) -> Joint {
        self.set("joint_axis", s(v))
    }
    /// `parent_point=` (a point name or a vector from the parent's mass centre).
    pub fn parent_point(self, v: &str) -> Joint {
        self.set("parent_point", s(v))
    }
    /// `child_point=` (a vector from the child's mass centre).
    pub fn child_point(self, v: &str) -> Joint {
        self.set("child_point", s(v))
    }
    /// `parent_interframe=` (a frame name or a vector).
    pub fn parent_interframe(self, v: &str) -> Joint {
        self.set("parent_interframe", s(v))
    }
    /// `child_interframe=` (a vector, or a particle's new frame).
    pub fn child_interframe(self, v: &str) -> Joint {
        self.set("child_interframe", s(v))
    }
    /// `SphericalJoint`'s `rot_type=` (`"BODY"`, `"SPACE"`).
    pub fn rot_type(self, v: &str) -> Joint {
        self.set("rot_type", s(v))
    }
    /// `SphericalJoint`'s `rot_order=` (`"123"`, `"XYZ"`).
    pub fn rot_order(self, v: &str) -> Joint {
        self.set("rot_order", s(v))
    }
    /// `SphericalJoint`'s `amounts=`.
    pub fn amounts(self, v: &[&str]) -> Joint {
        self.set("amounts", list(v))
    }
}

/// One actuator (`LinearSpring(k, LinearPathway(P, Q))` and its kin).
#[derive(Clone, Debug, PartialEq)]
pub struct Actuator(Table);

impl Actuator {
    fn along(kind: &str, key: &str, value: &str, pathway: &[&str]) -> Actuator {
        let mut t = Table::new();
        t.insert("type".into(), s(kind));
        t.insert(key.into(), s(value));
        t.insert("pathway".into(), list(pathway));
        Actuator(t)
    }
    /// `LinearSpring(stiffness, pathway)`.
    pub fn linear_spring(stiffness: &str, pathway: &[&str]) -> Actuator {
        Actuator::along("LinearSpring", "stiffness", stiffness, pathway)
    }
    /// `LinearSpring`'s `equilibrium_length=`.
    pub fn equilibrium_length(mut self, v: &str) -> Actuator {
        self.0.insert("equilibrium_length".into(), s(v));
        self
    }
    /// `LinearDamper(damping, pathway)`.
    pub fn linear_damper(damping: &str, pathway: &[&str]) -> Actuator {
        Actuator::along("LinearDamper", "damping", damping, pathway)
    }
    /// `ForceActuator(force, pathway)`.
    pub fn force(force: &str, pathway: &[&str]) -> Actuator {
        Actuator::along("ForceActuator", "force", force, pathway)
    }
    /// `TorqueActuator(torque, axis, target_frame)` (a frame or a rigid body).
    pub fn torque(torque: &str, axis: &str, target_frame: &str) -> Actuator {
        let mut t = Table::new();
        t.insert("type".into(), s("TorqueActuator"));
        t.insert("torque".into(), s(torque));
        t.insert("axis".into(), s(axis));
        t.insert("target_frame".into(), s(target_frame));
        Actuator(t)
    }
    /// `TorqueActuator`'s `reaction_frame=`.
    pub fn reaction_frame(mut self, v: &str) -> Actuator {
        self.0.insert("reaction_frame".into(), s(v));
        self
    }
    /// `TorqueActuator.at_pin_joint(torque, pin_joint)`.
    pub fn at_pin_joint(torque: &str, pin_joint: &str) -> Actuator {
        let mut t = Table::new();
        t.insert("type".into(), s("TorqueActuator"));
        t.insert("torque".into(), s(torque));
        t.insert("pin_joint".into(), s(pin_joint));
        Actuator(t)
    }
}

/// A system of bodies, joints, loads and actuators (SymPy's `System`), turned into a
/// validated [`Model`] by [`SystemBuilder::build`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SystemBuilder {
    head: Table,
    /// `[parameters]` and `[inputs]` in call order (a [`Table`] would sort them).
    parameters: Vec<(String, f64)>,
    inputs: Vec<(String, f64)>,
    bodies: Vec<Value>,
    particles: Vec<Value>,
    joints: Vec<Value>,
    loads: Vec<Value>,
    actuators: Vec<Value>,
}

impl SystemBuilder {
    /// `System.from_newtonian(ground)`: the model `name` whose ground is the inertial frame
    /// `frame` with its fixed point `origin`.
    pub fn from_newtonian(name: &str, frame: &str, origin: &str) -> SystemBuilder {
        let mut head = Table::new();
        head.insert("name".into(), s(name));
        head.insert("inertial_frame".into(), s(frame));
        head.insert("origin".into(), s(origin));
        SystemBuilder {
            head,
            ..SystemBuilder::default()
        }
    }
    /// A parameter and its default value (in call order).
    pub fn parameter(&mut self, name: &str, value: f64) -> &mut SystemBuilder {
        self.parameters.push((name.into(), value));
        self
    }
    /// An input and its default value (in call order).
    pub fn input(&mut self, name: &str, value: f64) -> &mut SystemBuilder {
        self.inputs.push((name.into(), value));
        self
    }
    /// `RigidBody(name, mass=…)` with its own frame `NAME_frame` and mass centre
    /// `NAME_masscenter`; `inertia` as `[("xx", "…"), …]` in that frame (missing: 0).
    pub fn rigid_body(
        &mut self,
        name: &str,
        mass: &str,
        inertia: &[(&str, &str)],
    ) -> &mut SystemBuilder {
        let mut t = Table::new();
        t.insert("name".into(), s(name));
        t.insert("mass".into(), s(mass));
        let i: Table = inertia.iter().map(|(k, v)| (k.to_string(), s(v))).collect();
        t.insert("inertia".into(), Value::Table(i));
        self.bodies.push(Value::Table(t));
        self
    }
    /// `Particle(name, mass=…)` with its own point `NAME_masscenter`.
    pub fn particle(&mut self, name: &str, mass: &str) -> &mut SystemBuilder {
        let mut t = Table::new();
        t.insert("name".into(), s(name));
        t.insert("mass".into(), s(mass));
        self.particles.push(Value::Table(t));
        self
    }
    /// `add_joints`.
    pub fn add_joints(&mut self, joints: impl IntoIterator<Item = Joint>) -> &mut SystemBuilder {
        self.joints
            .extend(joints.into_iter().map(|j| Value::Table(j.0)));
        self
    }
    /// `add_actuators`.
    pub fn add_actuators(
        &mut self,
        actuators: impl IntoIterator<Item = Actuator>,
    ) -> &mut SystemBuilder {
        self.actuators
            .extend(actuators.into_iter().map(|a| Value::Table(a.0)));
        self
    }
    /// `add_loads(Force(point, force))`.
    pub fn add_force(&mut self, point: &str, force: &str) -> &mut SystemBuilder {
        let t: Table = [
            ("point".to_string(), s(point)),
            ("force".to_string(), s(force)),
        ]
        .into_iter()
        .collect();
        self.loads.push(Value::Table(t));
        self
    }
    /// `add_loads(Torque(frame, torque))`.
    pub fn add_torque(&mut self, frame: &str, torque: &str) -> &mut SystemBuilder {
        let t: Table = [
            ("frame".to_string(), s(frame)),
            ("torque".to_string(), s(torque)),
        ]
        .into_iter()
        .collect();
        self.loads.push(Value::Table(t));
        self
    }
    /// `apply_uniform_gravity(acceleration)`.
    pub fn apply_uniform_gravity(&mut self, acceleration: &str) -> &mut SystemBuilder {
        self.head.insert("gravity".into(), s(acceleration));
        self
    }
    /// The model file this system is.
    pub fn to_toml_string(&self) -> String {
        let mut out = toml::to_string(&self.head).unwrap_or_default();
        for (key, table) in [("parameters", &self.parameters), ("inputs", &self.inputs)] {
            if !table.is_empty() {
                out.push_str(&format!("\n[{key}]\n"));
                for (k, v) in table {
                    let one: Table = [(k.clone(), Value::Float(*v))].into_iter().collect();
                    out.push_str(&toml::to_string(&one).unwrap_or_default());
                }
            }
        }
        let mut t = Table::new();
        for (key, items) in [
            ("bodies", &self.bodies),
            ("particles", &self.particles),
            ("joints", &self.joints),
            ("loads", &self.loads),
            ("actuators", &self.actuators),
        ] {
            if !items.is_empty() {
                t.insert(key.into(), Value::Array(items.clone()));
            }
        }
        out.push('\n');
        out.push_str(
            &toml::to_string(&t).unwrap_or_else(|e| format!("# cannot write the model: {e}\n")),
        );
        out
    }
    /// The validated model (`System.form_eoms` then is [`Model::derive`]).
    pub fn build(&self) -> Result<Model, ModelError> {
        let name = self
            .head
            .get("name")
            .and_then(Value::as_str)
            .unwrap_or("model");
        Model::from_str(&self.to_toml_string(), &format!("{name}.toml"))
    }
}
