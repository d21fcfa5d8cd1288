//! URDF robot files: XML text → a typed, exact, located [`Urdf`] → the chain root → tip.
//!
//! The pipeline mirrors the TOML front end: parse (XML syntax, via `roxmltree`, which keeps the
//! byte range of every node and attribute value) → read (each element's values, in `xml`) →
//! check the tree (links and joints that relate, in `tree`). Every problem found is kept and
//! rendered by [`Diagnostics`] as `file:line:col: error: …`, like a description error.
//!
//! Numbers keep their exact decimal text: `0.089159` is read as `89159/10⁶` by
//! [`Rational::parse_decimal`], never through `f64`, so `1.57079632679` stays distinguishable
//! from `π/2`. Only the elements the model needs are read (`<link>` with `<inertial>`,
//! `<joint>` with `<parent>`, `<child>`, `<origin>`, `<axis>`, `<limit>`); visual, collision,
//! gazebo, transmission and every other element or attribute is ignored. [`import`] turns a
//! chain into the description's entries, for the `[urdf]` table; `export` prints the same
//! entries as a self-contained description (`mmgen import`); [`misplaced`] is the error for a
//! URDF given where a description is expected.

// Only the command line prints descriptions; the proc-macro builds mmgen without it.
#[cfg(feature = "cli")]
pub(crate) mod export;
pub(crate) mod import;
pub(crate) mod misplaced;
mod tree;
mod xml;

use core::ops::Range;

use super::diagnostic::{Diagnostic, Diagnostics};
use super::model::{Inertia, JointKind};
use crate::sym::Rational;

pub use tree::Chain;

/// A value read from the URDF with the byte range of its text (a default value carries the
/// range of the element it was defaulted for).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Located<T> {
    /// The value.
    pub value: T,
    /// Byte range of its text in the URDF source.
    pub span: Range<usize>,
}

/// A pose of a frame in its parent frame, as URDF's `<origin xyz="…" rpy="…"/>`: translation
/// `xyz` in metres, then fixed-axis roll–pitch–yaw `rpy` in radians, `R = Rz(y)·Ry(p)·Rx(r)`.
/// Both default to zeros.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UrdfOrigin {
    /// Translation, m.
    pub xyz: [Located<Rational>; 3],
    /// Roll, pitch, yaw, rad, exactly as written.
    pub rpy: [Located<Rational>; 3],
}

/// The six independent entries of a link's inertia tensor about its centre of mass, in the
/// inertial frame, kg·m².
#[derive(Clone, Debug, PartialEq, Eq)]
#[allow(missing_docs)]
pub struct UrdfInertia {
    pub ixx: Located<Rational>,
    pub ixy: Located<Rational>,
    pub ixz: Located<Rational>,
    pub iyy: Located<Rational>,
    pub iyz: Located<Rational>,
    pub izz: Located<Rational>,
}

impl UrdfInertia {
    /// The tensor without its source locations.
    pub fn tensor(&self) -> Inertia {
        Inertia {
            xx: self.ixx.value.clone(),
            yy: self.iyy.value.clone(),
            zz: self.izz.value.clone(),
            xy: self.ixy.value.clone(),
            xz: self.ixz.value.clone(),
            yz: self.iyz.value.clone(),
        }
    }
}

/// A link's `<inertial>`: mass (kg, ≥ 0), the inertial frame in the link frame (its origin is
/// the centre of mass), and the inertia about the centre of mass in that frame. The tensor has
/// been checked to be physically realisable.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UrdfInertial {
    /// The inertial frame in the link frame.
    pub origin: UrdfOrigin,
    /// Mass, kg.
    pub mass: Located<Rational>,
    /// Inertia about the centre of mass in the inertial frame, kg·m².
    pub inertia: UrdfInertia,
}

/// One `<link>`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UrdfLink {
    /// The link's unique name.
    pub name: Located<String>,
    /// Its mass properties; `None` is a massless link (URDF semantics).
    pub inertial: Option<UrdfInertial>,
    /// Byte range of the whole `<link>` element.
    pub span: Range<usize>,
}

/// The joint types mmgen reads. URDF's `floating` and `planar` are refused when reading.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UrdfJointKind {
    /// Rotation about the axis, with limits.
    Revolute,
    /// Rotation about the axis without limits; the same joint as revolute for the model.
    Continuous,
    /// Translation along the axis.
    Prismatic,
    /// No motion: the child is rigidly attached to the parent.
    Fixed,
}

impl UrdfJointKind {
    /// The model's joint kind of a movable joint (continuous is revolute); `None` for fixed.
    pub fn movable(self) -> Option<JointKind> {
        match self {
            Self::Revolute | Self::Continuous => Some(JointKind::Revolute),
            Self::Prismatic => Some(JointKind::Prismatic),
            Self::Fixed => None,
        }
    }
}

/// A joint's `<limit>`; each attribute as written, absent ones `None`. Position limits in rad
/// or m, velocity in rad/s or m/s, effort in N·m or N.
#[derive(Clone, Debug, PartialEq, Eq)]
#[allow(missing_docs)]
pub struct UrdfLimit {
    pub lower: Option<Located<Rational>>,
    pub upper: Option<Located<Rational>>,
    pub velocity: Option<Located<Rational>>,
    pub effort: Option<Located<Rational>>,
}

/// One `<joint>`: the child link's frame is the joint frame `origin` (in the parent link's
/// frame) moved by the joint variable about or along `axis`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UrdfJoint {
    /// The joint's unique name.
    pub name: Located<String>,
    /// Its type.
    pub kind: Located<UrdfJointKind>,
    /// The parent link's name (an existing link).
    pub parent: Located<String>,
    /// The child link's name (an existing link).
    pub child: Located<String>,
    /// The joint frame in the parent link's frame; zeros when absent.
    pub origin: UrdfOrigin,
    /// The axis in the joint frame, as written (not normalised, never zero); (1, 0, 0) when
    /// absent. Ignored for fixed joints, so not checked for them.
    pub axis: [Located<Rational>; 3],
    /// The `<limit>` element, if any.
    pub limit: Option<UrdfLimit>,
    /// Byte range of the whole `<joint>` element.
    pub span: Range<usize>,
}

/// A URDF robot whose links form one tree: every link but the root is the child of exactly
/// one joint, and every joint joins two existing links.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Urdf {
    /// The `<robot name="…">`, if given.
    pub name: Option<Located<String>>,
    /// The links, in file order.
    pub links: Vec<UrdfLink>,
    /// The joints, in file order.
    pub joints: Vec<UrdfJoint>,
    /// Who is whose parent.
    tree: tree::Tree,
    /// Where the `<robot>` element starts, for problems of the robot as a whole.
    robot_span: Range<usize>,
    file: String,
    source: String,
}

impl Urdf {
    /// Reads a URDF file; messages name it as given.
    ///
    /// # Errors
    /// [`super::LoadError::Io`] if it cannot be read, [`super::LoadError::Invalid`] with every
    /// problem found otherwise.
    pub fn from_path(path: &std::path::Path) -> Result<Urdf, super::LoadError> {
        let source = std::fs::read_to_string(path).map_err(|reason| super::LoadError::Io {
            path: path.to_path_buf(),
            reason,
        })?;
        Ok(Urdf::parse(&path.display().to_string(), &source)?)
    }

    /// Parses URDF text. `file` names the source in messages.
    ///
    /// # Errors
    /// Every XML syntax, value and tree problem found, rendered by [`Diagnostics`]'s `Display`.
    pub fn parse(file: &str, source: &str) -> Result<Urdf, Diagnostics> {
        let fail = |items| diagnostics(file, source, items);
        let read = xml::read(source).map_err(fail)?;
        let mut errors = read.errors;
        let checked = tree::check(&read.links, &read.edges, &mut errors);
        match (read.robot, checked) {
            (Some(robot), Some(tree)) if errors.is_empty() => Ok(Urdf {
                name: robot.name,
                links: robot.links,
                joints: robot.joints,
                tree,
                robot_span: robot.span,
                file: file.to_owned(),
                source: source.to_owned(),
            }),
            _ => Err(fail(errors)),
        }
    }

    /// `file:line:col` of a byte offset in the URDF.
    pub(crate) fn location(&self, offset: usize) -> String {
        let (line, col, _) = super::diagnostic::locate(&self.source, offset);
        format!("{}:{line}:{col}", self.file)
    }

    /// The file, as messages name it.
    pub fn file(&self) -> &str {
        &self.file
    }

    /// A name for the robot: the `<robot name>` (else `fallback`) as [`robot_identifier`].
    pub(crate) fn identifier_name(&self, fallback: &str) -> String {
        robot_identifier(self.name.as_ref().map_or(fallback, |n| n.value.as_str()))
    }

    /// The link named `name`, if there is one.
    pub fn link(&self, name: &str) -> Option<&UrdfLink> {
        self.links.iter().find(|l| l.name.value == name)
    }

    /// The joint named `name`, if there is one.
    pub fn joint(&self, name: &str) -> Option<&UrdfJoint> {
        self.joints.iter().find(|j| j.name.value == name)
    }

    /// The root link: the one link that is no joint's child.
    pub fn root(&self) -> &UrdfLink {
        &self.links[self.tree.root]
    }

    /// The joint whose child is link `link` (an index into [`Urdf::links`]); `None` for the root.
    pub fn parent_joint(&self, link: usize) -> Option<&UrdfJoint> {
        self.tree
            .parent_joint
            .get(link)
            .copied()
            .flatten()
            .map(|j| &self.joints[j])
    }

    /// [`Urdf::chain`] with the problem as one diagnostic, for a caller that locates it itself.
    pub(crate) fn chain_located(&self, root: Option<&str>, tip: &str) -> Result<Chain, Diagnostic> {
        tree::chain(self, root, tip)
    }

    /// The joints below link `root` (an index into [`Urdf::links`]) with their child links,
    /// parents first (breadth-first, each link's joints in file order).
    pub(crate) fn below(&self, root: usize) -> Vec<(usize, usize)> {
        tree::below(self, root)
    }

    /// Diagnostics located in this URDF.
    pub(crate) fn diagnostics(&self, items: Vec<Diagnostic>) -> Diagnostics {
        diagnostics(&self.file, &self.source, items)
    }

    /// The chain from link `root` (default: the URDF's root link) to link `tip`; see [`Chain`].
    ///
    /// # Errors
    /// A located diagnostic, with a suggestion of a near name, if `root` or `tip` is not a link,
    /// and one if `tip` does not lie below `root`.
    pub fn chain(&self, root: Option<&str>, tip: &str) -> Result<Chain, Diagnostics> {
        tree::chain(self, root, tip).map_err(|d| diagnostics(&self.file, &self.source, vec![d]))
    }
}

/// `given` lowercased and made an identifier (`[a-z][a-z0-9_]*`, `robot` if empty), as a
/// description's `name` must be: `Corner-Case 2` is `corner_case_2`.
pub(crate) fn robot_identifier(given: &str) -> String {
    let mut name: String = given
        .chars()
        .map(|c| {
            let c = c.to_ascii_lowercase();
            if c.is_ascii_lowercase() || c.is_ascii_digit() {
                c
            } else {
                '_'
            }
        })
        .collect();
    if name.is_empty() {
        name.push_str("robot");
    } else if !name.starts_with(|c: char| c.is_ascii_lowercase()) {
        name.insert_str(0, "robot_");
    }
    name
}

/// Diagnostics of one URDF, sorted by position, duplicates dropped.
fn diagnostics(file: &str, source: &str, mut items: Vec<Diagnostic>) -> Diagnostics {
    items.sort_by_key(|d| (d.span.start, d.span.end));
    items.dedup();
    Diagnostics {
        file: file.to_owned(),
        source: source.to_owned(),
        items,
    }
}
