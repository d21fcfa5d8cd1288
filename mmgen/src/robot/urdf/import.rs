//! A URDF chain → the description's entries: the platform's motions, the platform body, and
//! every URDF joint below the root, as the same [`Entry`]s a `[[joint]]` table reads into.
//!
//! - The platform moves the root link by x, y (world axes) and yaw (about world z), the chosen
//!   subset in that order; its frame is `Trans(x, y, 0)·Rot_z(yaw)`, and the root link sits at
//!   `mount` in it. The last motion carries the platform body: the optional `body` (in the
//!   platform frame), the root link's inertial and everything merged into it.
//! - Each URDF joint below the root is an entry hanging from its parent link's entry: the
//!   movable joints on the path root → tip move (continuous joints are revolute); every other
//!   joint — fixed, or movable off the path (wheels, fingers) — is fixed at zero, so assembly
//!   merges its child's body into the link it hangs from.
//! - URDF semantics: the joint's `origin` is the child frame in the parent frame, `rpy`
//!   fixed-axis (`Rz(y)·Ry(p)·Rx(r)`), the motion about or along `axis` in the joint frame, and
//!   the inertial `origin` places the centre of mass and turns the inertia's axes.
//!
//! Entries come in breadth-first order from the root, so a parent entry always precedes its
//! children and the path's movable joints appear in path order.

use super::{Chain, Urdf, UrdfInertial, UrdfLimit, UrdfOrigin};
use crate::robot::assemble::Entry;
use crate::robot::diagnostic::Diagnostic;
use crate::robot::exact::Exact;
use crate::robot::frames::{self, Angles, TooManyAngles};
use crate::robot::model::{ConstAngle, Frame, Geometry, JointKind, Limits, Link};
use crate::sym::matrix::{constant_vec, transpose};
use crate::sym::{MAX_CONSTANT_ANGLES, Rational};

/// A platform motion of the root link.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Motion {
    /// Along world x.
    X,
    /// Along world y.
    Y,
    /// About world z.
    Yaw,
}

impl Motion {
    /// Every motion, in the order a platform lists them.
    pub const ALL: [Motion; 3] = [Self::X, Self::Y, Self::Yaw];

    /// Its name, as a joint name and in `motions = [...]`.
    pub fn name(self) -> &'static str {
        match self {
            Self::X => "x",
            Self::Y => "y",
            Self::Yaw => "yaw",
        }
    }

    /// The joint it is: a slide along x or y, a turn about z.
    pub fn kind(self) -> JointKind {
        match self {
            Self::X | Self::Y => JointKind::Prismatic,
            Self::Yaw => JointKind::Revolute,
        }
    }

    /// Its axis in the platform frame (the world's axes at zero): the `axis` of the same joint
    /// written as a `[[joint]]` table, and read the same way ([`Angles::axis_frame`]).
    pub fn axis(self) -> [Rational; 3] {
        let unit = |k: usize| core::array::from_fn(|i| Rational::from(i64::from(i == k)));
        match self {
            Self::X => unit(0),
            Self::Y => unit(1),
            Self::Yaw => unit(2),
        }
    }
}

/// The platform of a URDF description.
#[derive(Clone, Debug)]
pub(crate) struct UrdfPlatform {
    /// The root link's motions, in the order x, y, yaw.
    pub motions: Vec<Motion>,
    /// The root link's frame in the platform frame.
    pub mount: Frame,
    /// A body the URDF does not hold, in the platform frame.
    pub body: Option<Link>,
}

/// The entries of a URDF chain, and the entry of the tip link.
pub(crate) struct Imported {
    /// Platform motions, platform body, root link, then every joint below the root.
    pub entries: Vec<Entry>,
    /// The entry whose frame is the tip link's.
    pub tip: usize,
}

fn located_angle(
    urdf: &Urdf,
    angles: &mut Angles,
    value: &super::Located<Rational>,
    what: impl FnOnce() -> String,
) -> Result<ConstAngle, Diagnostic> {
    angles
        .angle(
            &Exact::rational(value.value.clone()),
            || urdf.location(value.span.start),
            what,
        )
        .map_err(|TooManyAngles| too_many_angles(value.span.clone()))
}

fn too_many_angles(span: core::ops::Range<usize>) -> Diagnostic {
    Diagnostic::new(
        span,
        format!(
            "more than {MAX_CONSTANT_ANGLES} distinct constant angles that are not multiples of π/2"
        ),
    )
}

/// `Trans(xyz)·Rz(y)Ry(p)Rx(r)`.
fn origin_frame(
    urdf: &Urdf,
    angles: &mut Angles,
    origin: &UrdfOrigin,
    owner: &str,
) -> Result<Frame, Diagnostic> {
    let names = ["roll", "pitch", "yaw"];
    let mut rpy = [ConstAngle::default(); 3];
    for (k, v) in origin.rpy.iter().enumerate() {
        rpy[k] = located_angle(urdf, angles, v, || format!("the {} of {owner}", names[k]))?;
    }
    let xyz = origin.xyz.clone().map(|x| x.value);
    Ok(frames::translation(constant_vec(&xyz))
        .then(&frames::rotation(frames::rpy(rpy[0], rpy[1], rpy[2]))))
}

/// The link's body in its own frame: centre of mass at the inertial origin, the inertia turned
/// by its rpy into the link's axes.
fn body(
    urdf: &Urdf,
    angles: &mut Angles,
    inertial: Option<&UrdfInertial>,
    owner: &str,
) -> Result<Link, Diagnostic> {
    let Some(inertial) = inertial else {
        return Ok(Link::default());
    };
    let frame = origin_frame(urdf, angles, &inertial.origin, owner)?;
    let local = Link::new(
        inertial.mass.value.clone(),
        &[Rational::ZERO, Rational::ZERO, Rational::ZERO],
        &inertial.inertia.tensor(),
    );
    Ok(frames::moved(&local, &frame))
}

fn limits(limit: Option<&UrdfLimit>, continuous: bool) -> Limits {
    let Some(l) = limit else {
        return Limits::default();
    };
    let exact =
        |x: &Option<super::Located<Rational>>| x.as_ref().map(|x| Exact::rational(x.value.clone()));
    Limits {
        // A continuous joint has no position limits, whatever <limit> says.
        lower: if continuous { None } else { exact(&l.lower) },
        upper: if continuous { None } else { exact(&l.upper) },
        velocity: exact(&l.velocity),
        acceleration: None,
        torque: exact(&l.effort),
    }
}

/// The entries of `chain` on `platform`.
///
/// # Errors
/// A diagnostic located in the URDF when its constant angles overflow the keys.
pub(crate) fn import(
    urdf: &Urdf,
    chain: &Chain,
    platform: &UrdfPlatform,
    angles: &mut Angles,
) -> Result<Imported, Diagnostic> {
    let mut entries = Vec::new();
    let massless = Link::default;
    for &motion in &platform.motions {
        // Axis-aligned: quarter turns, never a rounding or a symbol.
        let turn = angles
            .axis_frame(&motion.axis(), &String::new)
            .map_err(|TooManyAngles| too_many_angles(0..0))?;
        let kind = motion.kind();
        entries.push(Entry {
            name: motion.name().to_owned(),
            kind: Some(kind),
            geometry: Geometry::Frames {
                before: frames::rotation(turn.clone()),
                after: frames::rotation(transpose(&turn)),
            },
            parent: entries.len().checked_sub(1),
            body: massless(),
            limits: Limits::default(),
            friction: None,
        });
    }
    let platform_entry = entries.len().checked_sub(1);
    if let Some(b) = &platform.body {
        entries.push(fixed(
            "platform_body",
            Frame::identity(),
            platform_entry,
            b.clone(),
        ));
    }
    let root = &urdf.links[chain.root];
    let root_body = body(
        urdf,
        angles,
        root.inertial.as_ref(),
        &format!("link `{}`", root.name.value),
    )?;
    entries.push(fixed(
        &root.name.value,
        platform.mount.clone(),
        platform_entry,
        root_body,
    ));
    let mut entry_of_link = vec![None; urdf.links.len()];
    entry_of_link[chain.root] = Some(entries.len() - 1);

    for (j, child) in urdf.below(chain.root) {
        let joint = &urdf.joints[j];
        let owner = format!("joint `{}`", joint.name.value);
        let origin = origin_frame(urdf, angles, &joint.origin, &owner)?;
        let moving = chain.joints.contains(&j);
        let kind = joint.kind.value.movable().filter(|_| moving);
        let geometry = match kind {
            None => Geometry::Frames {
                before: origin,
                after: Frame::identity(),
            },
            Some(_) => {
                let axis = joint.axis.clone().map(|a| a.value);
                let span = joint.axis[0].span.start;
                let turn = angles
                    .axis_frame(&axis, &|| urdf.location(span))
                    .map_err(|TooManyAngles| too_many_angles(joint.axis[0].span.clone()))?;
                Geometry::Frames {
                    before: origin.then(&frames::rotation(turn.clone())),
                    after: frames::rotation(transpose(&turn)),
                }
            }
        };
        let child_link = &urdf.links[child];
        let b = body(
            urdf,
            angles,
            child_link.inertial.as_ref(),
            &format!("link `{}`", child_link.name.value),
        )?;
        let continuous = joint.kind.value == super::UrdfJointKind::Continuous;
        entries.push(Entry {
            name: joint.name.value.clone(),
            kind,
            geometry,
            parent: entry_of_link[urdf.tree.parent_link[j]],
            body: b,
            limits: limits(joint.limit.as_ref(), continuous),
            friction: None,
        });
        entry_of_link[child] = Some(entries.len() - 1);
    }
    let tip = entry_of_link[chain.tip].unwrap_or(entries.len() - 1);
    Ok(Imported { entries, tip })
}

fn fixed(name: &str, origin: Frame, parent: Option<usize>, body: Link) -> Entry {
    Entry {
        name: name.to_owned(),
        kind: None,
        geometry: Geometry::Frames {
            before: origin,
            after: Frame::identity(),
        },
        parent,
        body,
        limits: Limits::default(),
        friction: None,
    }
}
