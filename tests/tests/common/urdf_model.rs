//! An independent numeric model of a mobile manipulator read straight from URDF XML: the
//! reference against which mmgen's code generated from a URDF is checked.
//!
//! It shares no code with mmgen: the XML is read with `roxmltree`, numbers with
//! `str::parse::<f64>`, and the frames, the lumping of rigidly attached parts and the dynamics
//! are written out here. The dynamics is the textbook recursive Newton–Euler algorithm
//! (Luh, Walker & Paul, "On-line computational scheme for mechanical manipulators", 1980),
//! with every vector in world coordinates: a forward pass of angular velocities and
//! accelerations and of the accelerations of each body's frame origin (gravity entering as an
//! upward acceleration of the base), then a backward pass of forces and moments about each
//! joint's axis point.
//!
//! # URDF semantics (mmgen's documented ones)
//!
//! * Joints `revolute`, `continuous` (the same as revolute), `prismatic` and `fixed`;
//!   `floating` and `planar` are errors.
//! * A joint's `<origin xyz rpy>` is the child link's frame in the parent link's frame at
//!   q = 0, with `R = Rz(y)·Ry(p)·Rx(r)` (fixed-axis roll, pitch, yaw). A missing `<origin>` is
//!   the identity; a missing `xyz` or `rpy` is zero.
//! * `<axis xyz>` is a direction in the joint (child) frame, normalised; without `<axis>` (or
//!   without its `xyz`) it is (1, 0, 0). Child frame = parent · origin · Rot(axis, q) for a
//!   revolute joint, parent · origin · Trans(axis·q) for a prismatic one.
//! * `<inertial>`: `<origin xyz rpy>` is the inertial frame in the link frame (the centre of
//!   mass at `xyz`, the tensor given in the rotated axes, so `I_link = R I Rᵀ` about the centre
//!   of mass), `<mass value>`, `<inertia ixx ixy ixz iyy iyz izz>`. A link without `<inertial>`
//!   is massless.
//! * The arm joints are the movable joints on the path `root` → `tip`, in order. Everything
//!   else in the subtree below `root` (fixed joints on the path, and off the path both fixed
//!   and movable joints, the movable ones held at q = 0) is a rigid part of the link it hangs
//!   from. Links outside the subtree of `root` are not part of the model.
//!
//! # The mobile platform
//!
//! The generalised coordinates start with the platform's: a subset, in this order, of x and y
//! (translations along the world axes) and yaw (a rotation about world z); the platform frame
//! is `Trans(x, y, 0)·Rot_z(yaw)`. The root link's frame is `platform · mount`. The platform
//! body (the root link's inertial, everything rigidly attached to it, and an optional extra
//! body given in the platform frame) is carried by the last platform motion; the earlier ones
//! carry nothing. Without platform motions the root is fixed in the world.
//!
//! # Coordinates and frames
//!
//! The model is a serial chain of `n` joints: joint `i` moves body `i` relative to body `i − 1`
//! (the world for `i = 0`). Bodies `0..p` are the platform's (only body `p − 1` has mass, in the
//! platform frame); body `p + k` is the child link of arm joint `k`, in that link's frame.

#![allow(clippy::needless_range_loop)]

use std::collections::HashMap;

type V3 = [f64; 3];
type M3 = [[f64; 3]; 3];

const IDENTITY: M3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn scale(s: f64, a: V3) -> V3 {
    [s * a[0], s * a[1], s * a[2]]
}
fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn mat_vec(m: &M3, v: V3) -> V3 {
    [dot(m[0], v), dot(m[1], v), dot(m[2], v)]
}
fn mat_mul(a: &M3, b: &M3) -> M3 {
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    r
}
fn transpose(a: &M3) -> M3 {
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = a[j][i];
        }
    }
    r
}
fn mat_add(a: &M3, b: &M3) -> M3 {
    let mut r = *a;
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] += b[i][j];
        }
    }
    r
}
/// `R A Rᵀ`: a tensor given in rotated axes, expressed in the unrotated ones.
fn rotate_tensor(r: &M3, a: &M3) -> M3 {
    mat_mul(&mat_mul(r, a), &transpose(r))
}
/// `m (|d|² E − d dᵀ)`: the parallel-axis term of a point mass `m` at offset `d`.
fn parallel_axis(m: f64, d: V3) -> M3 {
    let d2 = dot(d, d);
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = m * (if i == j { d2 } else { 0.0 } - d[i] * d[j]);
        }
    }
    r
}

/// `Rz(y)·Ry(p)·Rx(r)`.
pub fn rpy_matrix(rpy: V3) -> M3 {
    let (sr, cr) = rpy[0].sin_cos();
    let (sp, cp) = rpy[1].sin_cos();
    let (sy, cy) = rpy[2].sin_cos();
    let rx = [[1.0, 0.0, 0.0], [0.0, cr, -sr], [0.0, sr, cr]];
    let ry = [[cp, 0.0, sp], [0.0, 1.0, 0.0], [-sp, 0.0, cp]];
    let rz = [[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]];
    mat_mul(&rz, &mat_mul(&ry, &rx))
}

/// The rotation by `angle` about the unit vector `u` (Rodrigues: `E + sin θ K + (1 − cos θ) K²`).
fn axis_angle(u: V3, angle: f64) -> M3 {
    let (s, c) = angle.sin_cos();
    let k = [[0.0, -u[2], u[1]], [u[2], 0.0, -u[0]], [-u[1], u[0], 0.0]];
    let k2 = mat_mul(&k, &k);
    let mut r = IDENTITY;
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] += s * k[i][j] + (1.0 - c) * k2[i][j];
        }
    }
    r
}

/// A rigid transform: `x ↦ rot·x + pos`.
#[derive(Clone, Copy, Debug)]
struct Frame {
    rot: M3,
    pos: V3,
}

impl Frame {
    const IDENTITY: Frame = Frame {
        rot: IDENTITY,
        pos: [0.0; 3],
    };

    fn then(&self, child: &Frame) -> Frame {
        Frame {
            rot: mat_mul(&self.rot, &child.rot),
            pos: add(self.pos, mat_vec(&self.rot, child.pos)),
        }
    }
}

/// One platform coordinate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Motion {
    /// Translation along world x.
    X,
    /// Translation along world y.
    Y,
    /// Rotation about world z.
    Yaw,
}

impl Motion {
    fn rank(self) -> usize {
        match self {
            Motion::X => 0,
            Motion::Y => 1,
            Motion::Yaw => 2,
        }
    }
    fn name(self) -> &'static str {
        ["x", "y", "yaw"][self.rank()]
    }
}

/// A rigid body: its mass, its centre of mass and its inertia tensor about the centre of mass,
/// both in the frame of the body it belongs to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Body {
    pub mass: f64,
    pub com: V3,
    pub inertia: M3,
}

impl Body {
    pub const MASSLESS: Body = Body {
        mass: 0.0,
        com: [0.0; 3],
        inertia: [[0.0; 3]; 3],
    };

    /// A body from its inertia entries in the order `ixx, iyy, izz, ixy, ixz, iyz`.
    pub fn new(mass: f64, com: V3, [ixx, iyy, izz, ixy, ixz, iyz]: [f64; 6]) -> Self {
        Body {
            mass,
            com,
            inertia: [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]],
        }
    }

    /// The parts as one body: total mass, the mass-weighted centre, and every part's tensor
    /// carried to that centre by the parallel-axis theorem. A massless whole has its centre at
    /// the origin (and the sum of the parts' own tensors).
    fn combine(parts: &[Body]) -> Body {
        let mass: f64 = parts.iter().map(|b| b.mass).sum();
        let com = if mass > 0.0 {
            let moment = parts
                .iter()
                .fold([0.0; 3], |s, b| add(s, scale(b.mass, b.com)));
            scale(1.0 / mass, moment)
        } else {
            [0.0; 3]
        };
        let inertia = parts.iter().fold([[0.0; 3]; 3], |s, b| {
            mat_add(
                &mat_add(&s, &b.inertia),
                &parallel_axis(b.mass, sub(b.com, com)),
            )
        });
        Body { mass, com, inertia }
    }

    /// The body described in `frame` (its centre and tensor in the frame's axes), expressed in
    /// the frame's parent.
    fn moved(&self, frame: &Frame) -> Body {
        Body {
            mass: self.mass,
            com: add(frame.pos, mat_vec(&frame.rot, self.com)),
            inertia: rotate_tensor(&frame.rot, &self.inertia),
        }
    }
}

/// The platform: its motions (a subset of x, y, yaw, in that order), the root link's mount on
/// it, and an optional extra body in the platform frame.
#[derive(Clone, Debug)]
pub struct PlatformSpec {
    pub motions: Vec<Motion>,
    pub mount_xyz: V3,
    pub mount_rpy: V3,
    pub body: Option<Body>,
}

impl PlatformSpec {
    /// No platform: the root link fixed at the world origin.
    pub fn fixed() -> Self {
        PlatformSpec {
            motions: Vec::new(),
            mount_xyz: [0.0; 3],
            mount_rpy: [0.0; 3],
            body: None,
        }
    }
}

/// One joint of the chain and the body it moves.
#[derive(Clone, Debug)]
struct Joint {
    revolute: bool,
    /// The joint frame in the previous body's frame (the world's for joint 0).
    origin: Frame,
    /// Unit axis in the joint frame.
    axis: V3,
    /// The moved body, in its own frame.
    body: Body,
}

/// The world frame of every body, each joint's world axis and a point on it.
struct Kinematics {
    frames: Vec<Frame>,
    axes: Vec<V3>,
    points: Vec<V3>,
}

/// The numeric model. See the module documentation for its semantics.
#[derive(Clone, Debug)]
pub struct UrdfModel {
    p: usize,
    names: Vec<String>,
    limits: Vec<Option<(f64, f64)>>,
    joints: Vec<Joint>,
    gravity: V3,
    /// The body the tip link belongs to (`None`: the world, when it does not move) and the tip
    /// link's frame in that body's frame.
    tip_body: Option<usize>,
    tip: Frame,
    tool_offset: V3,
}

// ---------------------------------------------------------------------------------------------
// Reading the XML.

struct UrdfLink {
    inertial: Body,
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Kind {
    Revolute,
    Prismatic,
    Fixed,
}

struct UrdfJoint {
    name: String,
    kind: Kind,
    parent: String,
    child: String,
    origin: Frame,
    axis: V3,
    limit: Option<(f64, f64)>,
}

fn numbers<const N: usize>(text: &str, what: &str) -> Result<[f64; N], String> {
    let values = text
        .split_whitespace()
        .map(|t| {
            t.parse::<f64>()
                .map_err(|e| format!("{what}: `{t}` is not a number ({e})"))
        })
        .collect::<Result<Vec<f64>, String>>()?;
    values
        .try_into()
        .map_err(|v: Vec<f64>| format!("{what}: {N} numbers expected, found {}", v.len()))
}

fn number(node: roxmltree::Node, attribute: &str, what: &str) -> Result<f64, String> {
    let text = node
        .attribute(attribute)
        .ok_or_else(|| format!("{what}: no `{attribute}`"))?;
    Ok(numbers::<1>(text, &format!("{what} `{attribute}`"))?[0])
}

fn element<'a, 'i>(node: roxmltree::Node<'a, 'i>, name: &str) -> Option<roxmltree::Node<'a, 'i>> {
    node.children().find(|c| c.has_tag_name(name))
}

/// `<origin xyz rpy>` (absent: identity; a missing attribute: zeros).
fn origin(node: roxmltree::Node, what: &str) -> Result<Frame, String> {
    let Some(o) = element(node, "origin") else {
        return Ok(Frame::IDENTITY);
    };
    let v = |a: &str| {
        o.attribute(a).map_or(Ok([0.0; 3]), |t| {
            numbers::<3>(t, &format!("{what} origin {a}"))
        })
    };
    Ok(Frame {
        rot: rpy_matrix(v("rpy")?),
        pos: v("xyz")?,
    })
}

fn read_link(node: roxmltree::Node, name: &str) -> Result<UrdfLink, String> {
    let Some(inertial) = element(node, "inertial") else {
        return Ok(UrdfLink {
            inertial: Body::MASSLESS,
        });
    };
    let what = format!("link `{name}` inertial");
    let frame = origin(inertial, &what)?;
    let mass = element(inertial, "mass").ok_or_else(|| format!("{what}: no <mass>"))?;
    let mass = number(mass, "value", &format!("{what} mass"))?;
    let tensor = element(inertial, "inertia").ok_or_else(|| format!("{what}: no <inertia>"))?;
    let i = |a: &str| number(tensor, a, &format!("{what} inertia"));
    let (ixx, ixy, ixz, iyy, iyz, izz) = (
        i("ixx")?,
        i("ixy")?,
        i("ixz")?,
        i("iyy")?,
        i("iyz")?,
        i("izz")?,
    );
    // In the inertial frame: centre at its origin, tensor in its axes.
    let own = Body::new(mass, [0.0; 3], [ixx, iyy, izz, ixy, ixz, iyz]);
    Ok(UrdfLink {
        inertial: own.moved(&frame),
    })
}

fn read_joint(node: roxmltree::Node) -> Result<UrdfJoint, String> {
    let name = node
        .attribute("name")
        .ok_or("a <joint> without a name")?
        .to_string();
    let what = format!("joint `{name}`");
    let kind = match node.attribute("type") {
        Some("revolute" | "continuous") => Kind::Revolute,
        Some("prismatic") => Kind::Prismatic,
        Some("fixed") => Kind::Fixed,
        Some(t @ ("floating" | "planar")) => {
            return Err(format!("{what}: {t} joints are not supported"));
        }
        Some(t) => return Err(format!("{what}: unknown joint type `{t}`")),
        None => return Err(format!("{what}: no type")),
    };
    let link = |tag: &str| -> Result<String, String> {
        element(node, tag)
            .and_then(|e| e.attribute("link"))
            .map(str::to_string)
            .ok_or_else(|| format!("{what}: no <{tag} link>"))
    };
    let axis = match element(node, "axis").and_then(|a| a.attribute("xyz")) {
        Some(t) => numbers::<3>(t, &format!("{what} axis"))?,
        None => [1.0, 0.0, 0.0],
    };
    let norm = dot(axis, axis).sqrt();
    if kind != Kind::Fixed && norm == 0.0 {
        return Err(format!("{what}: zero axis"));
    }
    let axis = if norm > 0.0 {
        scale(1.0 / norm, axis)
    } else {
        axis
    };
    let limit = match (node.attribute("type"), element(node, "limit")) {
        (Some("revolute" | "prismatic"), Some(l)) => {
            match (l.attribute("lower"), l.attribute("upper")) {
                (Some(_), Some(_)) => Some((
                    number(l, "lower", &format!("{what} limit"))?,
                    number(l, "upper", &format!("{what} limit"))?,
                )),
                _ => None,
            }
        }
        _ => None,
    };
    Ok(UrdfJoint {
        kind,
        parent: link("parent")?,
        child: link("child")?,
        origin: origin(node, &what)?,
        axis,
        limit,
        name,
    })
}

// ---------------------------------------------------------------------------------------------

impl UrdfModel {
    /// The model of the chain `root` → `tip` of `urdf_xml` on `platform`, with world `gravity`
    /// and the tool point at `tool_offset` in the tip link's frame.
    pub fn new(
        urdf_xml: &str,
        root: &str,
        tip: &str,
        platform: PlatformSpec,
        gravity: [f64; 3],
        tool_offset: [f64; 3],
    ) -> Result<Self, String> {
        let doc = roxmltree::Document::parse(urdf_xml).map_err(|e| format!("XML: {e}"))?;
        let robot = doc.root_element();
        if !robot.has_tag_name("robot") {
            return Err("the root element is not <robot>".into());
        }
        let mut links: HashMap<String, UrdfLink> = HashMap::new();
        let mut joints: Vec<UrdfJoint> = Vec::new();
        for node in robot.children().filter(|n| n.is_element()) {
            if node.has_tag_name("link") {
                let name = node.attribute("name").ok_or("a <link> without a name")?;
                if links
                    .insert(name.to_string(), read_link(node, name)?)
                    .is_some()
                {
                    return Err(format!("two links named `{name}`"));
                }
            } else if node.has_tag_name("joint") {
                joints.push(read_joint(node)?);
            }
        }
        let mut parent_joint: HashMap<&str, usize> = HashMap::new();
        let mut children: HashMap<&str, Vec<usize>> = HashMap::new();
        for (j, joint) in joints.iter().enumerate() {
            for l in [&joint.parent, &joint.child] {
                if !links.contains_key(l) {
                    return Err(format!("joint `{}`: no link `{l}`", joint.name));
                }
            }
            if parent_joint.insert(&joint.child, j).is_some() {
                return Err(format!("link `{}` has two parent joints", joint.child));
            }
            children.entry(&joint.parent).or_default().push(j);
        }
        for l in [root, tip] {
            if !links.contains_key(l) {
                return Err(format!("no link `{l}`"));
            }
        }

        // The path root → tip, walking up from the tip.
        let mut path: Vec<usize> = Vec::new();
        let mut link = tip;
        while link != root {
            let &j = parent_joint
                .get(link)
                .ok_or_else(|| format!("`{tip}` does not lie below `{root}`"))?;
            if path.len() > joints.len() {
                return Err("the joints form a cycle".into());
            }
            path.push(j);
            link = &joints[j].parent;
        }
        path.reverse();
        let arm: Vec<usize> = path
            .iter()
            .copied()
            .filter(|&j| joints[j].kind != Kind::Fixed)
            .collect();
        let arm_index: HashMap<usize, usize> =
            arm.iter().enumerate().map(|(k, &j)| (j, k)).collect();

        // Platform motions: a subset of x, y, yaw in that order.
        let motions = &platform.motions;
        if motions.windows(2).any(|w| w[0].rank() >= w[1].rank()) {
            return Err("platform motions must be a subset of x, y, yaw, in that order".into());
        }
        let p = motions.len();
        let mount = Frame {
            rot: rpy_matrix(platform.mount_rpy),
            pos: platform.mount_xyz,
        };

        // Walk the subtree of the root, giving every link to the body it moves with (None: the
        // platform) and its frame in that body's frame; each arm joint's frame in its parent
        // body's frame.
        let mut parts: Vec<Vec<Body>> = vec![Vec::new(); arm.len() + 1];
        let mut arm_origin: Vec<Option<Frame>> = vec![None; arm.len()];
        let mut tip_place: Option<(Option<usize>, Frame)> = None;
        let mut stack: Vec<(&str, Option<usize>, Frame)> = vec![(root, None, mount)];
        let mut visited = 0;
        while let Some((name, owner, frame)) = stack.pop() {
            visited += 1;
            if visited > links.len() {
                return Err("the joints form a cycle".into());
            }
            let slot = owner.map_or(0, |k| k + 1);
            parts[slot].push(links[name].inertial.moved(&frame));
            if name == tip {
                tip_place = Some((owner, frame));
            }
            for &j in children.get(name).map_or(&[][..], Vec::as_slice) {
                let joint = &joints[j];
                let at_joint = frame.then(&joint.origin);
                match arm_index.get(&j) {
                    Some(&k) => {
                        arm_origin[k] = Some(at_joint);
                        stack.push((&joint.child, Some(k), Frame::IDENTITY));
                    }
                    // Fixed, or movable off the path at q = 0: a rigid part of this body.
                    None => stack.push((&joint.child, owner, at_joint)),
                }
            }
        }
        let (tip_owner, tip_frame) = tip_place.expect("the tip lies below the root");

        let mut platform_parts = std::mem::take(&mut parts[0]);
        platform_parts.extend(platform.body);
        let platform_body = Body::combine(&platform_parts);

        let mut chain: Vec<Joint> = motions
            .iter()
            .enumerate()
            .map(|(i, m)| Joint {
                revolute: *m == Motion::Yaw,
                origin: Frame::IDENTITY,
                axis: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]][m.rank()],
                body: if i + 1 == p {
                    platform_body
                } else {
                    Body::MASSLESS
                },
            })
            .collect();
        for (k, &j) in arm.iter().enumerate() {
            chain.push(Joint {
                revolute: joints[j].kind == Kind::Revolute,
                origin: arm_origin[k].expect("every arm joint lies below the root"),
                axis: joints[j].axis,
                body: Body::combine(&parts[k + 1]),
            });
        }
        let tip_body = match tip_owner {
            Some(k) => Some(p + k),
            None => p.checked_sub(1),
        };

        let mut names: Vec<String> = motions.iter().map(|m| m.name().to_string()).collect();
        names.extend(arm.iter().map(|&j| joints[j].name.clone()));
        let mut limits = vec![None; p];
        limits.extend(arm.iter().map(|&j| joints[j].limit));
        Ok(UrdfModel {
            p,
            names,
            limits,
            joints: chain,
            gravity,
            tip_body,
            tip: tip_frame,
            tool_offset,
        })
    }

    /// All coordinates: the platform's, then the arm's.
    pub fn n(&self) -> usize {
        self.joints.len()
    }

    /// The platform's coordinates.
    pub fn p(&self) -> usize {
        self.p
    }

    /// `"x"`, `"y"`, `"yaw"` for the platform motions, then the URDF names of the arm joints.
    pub fn joint_names(&self) -> Vec<String> {
        self.names.clone()
    }

    /// `<limit lower upper>` of the arm joints (`None` for the platform, for continuous joints,
    /// and where the URDF gives no lower and upper).
    pub fn limits(&self) -> Vec<Option<(f64, f64)>> {
        self.limits.clone()
    }

    /// The combined rigid body of each of the `n` bodies, in that body's frame (see the module
    /// documentation): platform bodies first (massless but the last), then one per arm joint.
    pub fn bodies(&self) -> Vec<Body> {
        self.joints.iter().map(|j| j.body).collect()
    }

    /// The same chain with every body removed but `body` on body `i` (any values: the
    /// recursion is linear in mass, first moment and inertia).
    pub fn with_only_body(&self, i: usize, body: Body) -> Self {
        let mut alone = self.clone();
        for (k, j) in alone.joints.iter_mut().enumerate() {
            j.body = if k == i { body } else { Body::MASSLESS };
        }
        alone
    }

    fn kinematics(&self, q: &[f64]) -> Kinematics {
        assert_eq!(q.len(), self.n(), "q has n entries");
        let n = self.n();
        let mut k = Kinematics {
            frames: Vec::with_capacity(n),
            axes: Vec::with_capacity(n),
            points: Vec::with_capacity(n),
        };
        let mut parent = Frame::IDENTITY;
        for (i, joint) in self.joints.iter().enumerate() {
            let at_joint = parent.then(&joint.origin);
            let axis = mat_vec(&at_joint.rot, joint.axis);
            let frame = if joint.revolute {
                Frame {
                    rot: mat_mul(&at_joint.rot, &axis_angle(joint.axis, q[i])),
                    pos: at_joint.pos,
                }
            } else {
                Frame {
                    rot: at_joint.rot,
                    pos: add(at_joint.pos, scale(q[i], axis)),
                }
            };
            k.axes.push(axis);
            // A point on the joint's axis: the joint frame's origin (for a prismatic joint any
            // point will do; the moments are taken about the moved body's origin).
            k.points.push(frame.pos);
            k.frames.push(frame);
            parent = frame;
        }
        k
    }

    /// World ← body `i` (of all `n`; body `p + k` is the child link of arm joint `k`).
    pub fn body_frame(&self, q: &[f64], i: usize) -> (M3, V3) {
        let f = self.kinematics(q).frames[i];
        (f.rot, f.pos)
    }

    /// World ← the child link of arm joint `arm_joint` (counted from 0 among the arm joints).
    pub fn link_frame(&self, q: &[f64], arm_joint: usize) -> (M3, V3) {
        self.body_frame(q, self.p + arm_joint)
    }

    /// World ← the tip link.
    fn tip_frame(&self, q: &[f64]) -> Frame {
        match self.tip_body {
            Some(b) => self.kinematics(q).frames[b].then(&self.tip),
            None => self.tip,
        }
    }

    /// The tool point in the world.
    pub fn tool_point(&self, q: &[f64]) -> V3 {
        let f = self.tip_frame(q);
        add(f.pos, mat_vec(&f.rot, self.tool_offset))
    }

    /// The tip link's orientation in the world.
    pub fn tool_rotation(&self, q: &[f64]) -> M3 {
        self.tip_frame(q).rot
    }

    /// World centre of mass and world-axes tensor of every body.
    fn world_bodies(&self, k: &Kinematics) -> Vec<Body> {
        let frames = k.frames.iter();
        self.joints
            .iter()
            .zip(frames)
            .map(|(j, f)| j.body.moved(f))
            .collect()
    }

    /// Recursive Newton–Euler: the generalised forces for `q̈` at `(q, q̇)` under the world
    /// gravity `gravity`.
    fn rnea(&self, k: &Kinematics, qd: &[f64], qdd: &[f64], gravity: V3) -> Vec<f64> {
        let n = self.n();
        assert!(qd.len() == n && qdd.len() == n, "q̇ and q̈ have n entries");
        let bodies = self.world_bodies(k);
        // Forward: ω, ω̇ of each body, and the acceleration of its frame origin o_i.
        let (mut w, mut wd) = ([0.0; 3], [0.0; 3]);
        let mut a = scale(-1.0, gravity);
        let mut o_prev = [0.0; 3];
        let mut state: Vec<(V3, V3, V3)> = Vec::with_capacity(n);
        for i in 0..n {
            let z = k.axes[i];
            let o = k.frames[i].pos;
            let r = sub(o, o_prev);
            // The parent's acceleration at o_i, then the joint's contribution.
            a = add(a, add(cross(wd, r), cross(w, cross(w, r))));
            if self.joints[i].revolute {
                wd = add(wd, add(scale(qdd[i], z), scale(qd[i], cross(w, z))));
                w = add(w, scale(qd[i], z));
            } else {
                a = add(a, add(scale(qdd[i], z), scale(2.0 * qd[i], cross(w, z))));
            }
            state.push((w, wd, a));
            o_prev = o;
        }
        // Backward: force f_i and moment n_i (about o_i) that body i − 1 exerts on body i.
        let mut tau = vec![0.0; n];
        let (mut f_next, mut n_next, mut o_next) = ([0.0; 3], [0.0; 3], [0.0; 3]);
        for i in (0..n).rev() {
            let (w, wd, a) = state[i];
            let b = &bodies[i];
            let o = k.frames[i].pos;
            let rc = sub(b.com, o);
            let a_c = add(a, add(cross(wd, rc), cross(w, cross(w, rc))));
            let force = scale(b.mass, a_c);
            let moment = add(mat_vec(&b.inertia, wd), cross(w, mat_vec(&b.inertia, w)));
            let f = add(force, f_next);
            let m = add(
                add(moment, cross(rc, force)),
                add(n_next, cross(sub(o_next, o), f_next)),
            );
            tau[i] = if self.joints[i].revolute {
                dot(m, k.axes[i])
            } else {
                dot(f, k.axes[i])
            };
            (f_next, n_next, o_next) = (f, m, o);
        }
        tau
    }

    /// `τ = H(q) q̈ + C(q, q̇) q̇ + g(q)`.
    pub fn inverse_dynamics(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> Vec<f64> {
        self.rnea(&self.kinematics(q), qd, qdd, self.gravity)
    }

    /// `H(q)` (rows of columns: `h[i][j]`), column `j` the recursion's forces for a unit `q̈_j`
    /// at rest without gravity.
    pub fn mass_matrix(&self, q: &[f64]) -> Vec<Vec<f64>> {
        let n = self.n();
        let k = self.kinematics(q);
        let zero = vec![0.0; n];
        let mut h = vec![vec![0.0; n]; n];
        for j in 0..n {
            let mut e = vec![0.0; n];
            e[j] = 1.0;
            let column = self.rnea(&k, &zero, &e, [0.0; 3]);
            for i in 0..n {
                h[i][j] = column[i];
            }
        }
        h
    }

    /// `C(q, q̇) q̇`: the recursion at `q̈ = 0` without gravity.
    pub fn coriolis_qd(&self, q: &[f64], qd: &[f64]) -> Vec<f64> {
        let n = self.n();
        self.rnea(&self.kinematics(q), qd, &vec![0.0; n], [0.0; 3])
    }

    /// `g(q)`: the recursion at rest.
    pub fn gravity(&self, q: &[f64]) -> Vec<f64> {
        let n = self.n();
        self.rnea(
            &self.kinematics(q),
            &vec![0.0; n],
            &vec![0.0; n],
            self.gravity,
        )
    }

    /// `V(q) = −Σ m_i g·c_i` (zero at the world origin).
    pub fn potential_energy(&self, q: &[f64]) -> f64 {
        let k = self.kinematics(q);
        -self
            .world_bodies(&k)
            .iter()
            .map(|b| b.mass * dot(self.gravity, b.com))
            .sum::<f64>()
    }

    /// `T(q, q̇) = Σ ½ m_i |v_ci|² + ½ ω_iᵀ I_i ω_i`, with each body's velocities summed from the
    /// geometric Jacobian columns (`z_j × (c_i − p_j)` and `z_j` for a revolute joint `j ≤ i`,
    /// `z_j` for a prismatic one): a route independent of the recursion.
    pub fn kinetic_energy(&self, q: &[f64], qd: &[f64]) -> f64 {
        let k = self.kinematics(q);
        let bodies = self.world_bodies(&k);
        let mut t = 0.0;
        for (i, b) in bodies.iter().enumerate() {
            let (mut v, mut w) = ([0.0; 3], [0.0; 3]);
            for j in 0..=i {
                let z = k.axes[j];
                if self.joints[j].revolute {
                    w = add(w, scale(qd[j], z));
                    v = add(v, scale(qd[j], cross(z, sub(b.com, k.points[j]))));
                } else {
                    v = add(v, scale(qd[j], z));
                }
            }
            t += 0.5 * b.mass * dot(v, v) + 0.5 * dot(w, mat_vec(&b.inertia, w));
        }
        t
    }
}
