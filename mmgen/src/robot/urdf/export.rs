//! A URDF chain → the equivalent self-contained description, as TOML text: what
//! `mmgen import` prints, for review and editing.
//!
//! The text reads back to the same model as a description with an `[urdf]` table naming the
//! same chain on the same platform (without `mount` or `body`), because it lists the same
//! entries in the same order ([`super::import`]):
//!
//! - the platform's motions as `[[joint]]` tables given the URDF way, massless: x and y
//!   prismatic along `[1, 0, 0]` and `[0, 1, 0]`, yaw revolute about `[0, 0, 1]`
//!   ([`Motion::axis`]);
//! - the root link as a `type = "fixed"` joint on the last motion, with the root link's
//!   inertial: the platform body;
//! - every URDF joint below the root, parents first ([`Urdf::below`]), with `origin`, `axis`
//!   and `type`, and `parent` where it is not the entry just before. Movable joints off the path
//!   to the tip (wheels, fingers) become `type = "fixed"`, frozen at zero, as the import freezes
//!   them. Each carries its child link's inertial (`mass`, `com`, `inertia`, `inertia_rpy`) and,
//!   when it moves, its `<limit>` (position limits only for revolute and prismatic joints,
//!   `effort` as `torque`).
//!
//! Every number is printed as its exact decimal text (`Rational::to_decimal`), or as an exact
//! expression string where a TOML number would not hold it, so the reading is exact: the same
//! rationals, the same quarter-turn roundings and the same constant-angle symbols, in the same
//! order. Names that are not identifiers (`base_link-base_fixed_joint`) are made identifiers
//! (`base_link_base_fixed_joint`), and kept unique; the comment above an entry gives the URDF's.

use std::collections::BTreeSet;
use std::fmt::Write;

use super::import::Motion;
use super::{Chain, Located, Urdf, UrdfInertial, UrdfJoint, UrdfJointKind, UrdfLimit, UrdfOrigin};
use crate::robot::model::JointKind;
use crate::sym::Rational;

/// What `mmgen import` was asked for, besides the chain.
pub(crate) struct Settings<'a> {
    /// The robot's name: a lowercase identifier.
    pub name: &'a str,
    /// The root link's platform motions, in the order x, y, yaw.
    pub motions: &'a [Motion],
    /// The command line that asked, quoted in the header.
    pub command: &'a str,
}

/// Unique identifier names for the entries.
#[derive(Default)]
struct Names {
    taken: BTreeSet<String>,
}

impl Names {
    /// `wanted` as an identifier (`[A-Za-z_][A-Za-z0-9_]*`), with `_2`, `_3`, … appended if an
    /// earlier entry holds it.
    fn claim(&mut self, wanted: &str) -> String {
        let mut base: String = wanted
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || c == '_' {
                    c
                } else {
                    '_'
                }
            })
            .collect();
        if !base.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_') {
            base.insert(0, '_');
        }
        let mut name = base.clone();
        let mut k = 2;
        while self.taken.contains(&name) {
            name = format!("{base}_{k}");
            k += 1;
        }
        self.taken.insert(name.clone());
        name
    }
}

/// A number as TOML that reads back exactly: its decimal text where TOML holds it as a number,
/// else that text (or `num/den`) as an expression string.
fn number(x: &Rational) -> String {
    match x.to_decimal() {
        Some(text) if plain(&text) => text,
        Some(text) => format!("\"{text}\""),
        None => format!("\"{x}\""),
    }
}

/// Whether TOML keeps `text` as a number: an integer within i64, or a float whose nearest
/// `f64` is finite and, for a non-zero value, not zero (the reader keeps the literal text, but
/// a TOML parser may refuse what overflows).
fn plain(text: &str) -> bool {
    if text.contains('.') {
        text.parse::<f64>()
            .is_ok_and(|f| f.is_finite() && f != 0.0 && text.len() <= 64)
    } else {
        text.parse::<i64>().is_ok()
    }
}

fn vector(x: &[Rational; 3]) -> String {
    let items: Vec<String> = x.iter().map(number).collect();
    format!("[{}]", items.join(", "))
}

fn values(x: &[Located<Rational>; 3]) -> [Rational; 3] {
    x.clone().map(|v| v.value)
}

fn is_zero(x: &[Rational; 3]) -> bool {
    x.iter().all(Rational::is_zero)
}

/// `origin = { xyz = [...], rpy = [...] }` without its zero parts; `None` for the identity.
fn origin(o: &UrdfOrigin) -> Option<String> {
    let (xyz, rpy) = (values(&o.xyz), values(&o.rpy));
    let mut parts = Vec::new();
    if !is_zero(&xyz) {
        parts.push(format!("xyz = {}", vector(&xyz)));
    }
    if !is_zero(&rpy) {
        parts.push(format!("rpy = {}", vector(&rpy)));
    }
    (!parts.is_empty()).then(|| format!("origin = {{ {} }}", parts.join(", ")))
}

/// `text` as comment lines of at most 96 characters (longer words stay whole).
fn wrapped(text: &str) -> String {
    let mut out = String::new();
    let mut line = String::from("#");
    for word in comment(text).split_whitespace() {
        if line.len() > 1 && line.chars().count() + 1 + word.chars().count() > 96 {
            out.push_str(&line);
            out.push('\n');
            line = String::from("#");
        }
        line.push(' ');
        line.push_str(word);
    }
    out.push_str(&line);
    out.push('\n');
    out
}

/// Text for a comment: one line, whatever the URDF's names hold.
fn comment(text: &str) -> String {
    text.chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .collect()
}

/// The body keys of a link: `mass`, and `com`, `inertia`, `inertia_rpy` where they hold
/// anything (always `com` and `inertia` for a link with mass, as the reader requires).
fn body(out: &mut String, inertial: Option<&UrdfInertial>) {
    let Some(inertial) = inertial else {
        out.push_str("mass = 0\n");
        return;
    };
    let mass = &inertial.mass.value;
    let _ = writeln!(out, "mass = {}", number(mass));
    let com = values(&inertial.origin.xyz);
    let massive = mass.signum() > 0;
    if massive || !is_zero(&com) {
        let _ = writeln!(out, "com = {}", vector(&com));
    }
    let i = &inertial.inertia;
    let diagonal = [("xx", &i.ixx), ("yy", &i.iyy), ("zz", &i.izz)];
    let off = [("xy", &i.ixy), ("xz", &i.ixz), ("yz", &i.iyz)];
    let any = diagonal.iter().chain(&off).any(|(_, v)| !v.value.is_zero());
    if massive || any {
        let mut entries: Vec<String> = diagonal
            .iter()
            .map(|(k, v)| format!("{k} = {}", number(&v.value)))
            .collect();
        entries.extend(
            off.iter()
                .filter(|(_, v)| !v.value.is_zero())
                .map(|(k, v)| format!("{k} = {}", number(&v.value))),
        );
        let _ = writeln!(out, "inertia = {{ {} }}", entries.join(", "));
    }
    // Always when it turns, even for a massless link: the import reads these angles too.
    let rpy = values(&inertial.origin.rpy);
    if !is_zero(&rpy) {
        let _ = writeln!(out, "inertia_rpy = {}", vector(&rpy));
    }
}

/// `limits = { … }` of a moving joint, as the import reads `<limit>`; `None` if it gives none.
fn limits(limit: Option<&UrdfLimit>, kind: UrdfJointKind) -> Option<String> {
    let l = limit?;
    let positional = kind != UrdfJointKind::Continuous;
    let keys = [
        ("lower", l.lower.as_ref().filter(|_| positional)),
        ("upper", l.upper.as_ref().filter(|_| positional)),
        ("velocity", l.velocity.as_ref()),
        ("torque", l.effort.as_ref()),
    ];
    let parts: Vec<String> = keys
        .iter()
        .filter_map(|(k, v)| v.map(|v| format!("{k} = {}", number(&v.value))))
        .collect();
    (!parts.is_empty()).then(|| format!("limits = {{ {} }}", parts.join(", ")))
}

fn kind_name(kind: UrdfJointKind) -> &'static str {
    match kind {
        UrdfJointKind::Revolute => "revolute",
        UrdfJointKind::Continuous => "continuous",
        UrdfJointKind::Prismatic => "prismatic",
        UrdfJointKind::Fixed => "fixed",
    }
}

/// The description of `chain` on the platform of `settings`, as TOML text.
pub(crate) fn description(urdf: &Urdf, chain: &Chain, settings: &Settings<'_>) -> String {
    let below = urdf.below(chain.root);
    let root = &urdf.links[chain.root];
    let tip = &urdf.links[chain.tip];

    // Names: the motions and the moving joints first, as the model shows them.
    let mut names = Names::default();
    for m in settings.motions {
        names.claim(m.name());
    }
    let mut joint_names = vec![String::new(); urdf.joints.len()];
    for &j in &chain.joints {
        joint_names[j] = names.claim(&urdf.joints[j].name.value);
    }
    let root_name = names.claim(&root.name.value);
    for &(j, _) in &below {
        if !chain.joints.contains(&j) {
            joint_names[j] = names.claim(&urdf.joints[j].name.value);
        }
    }
    // The entry whose frame is each link's: the root's, or its parent joint's.
    let entry_of_link = |link: usize| match urdf.tree.parent_joint[link] {
        Some(j) if link != chain.root => joint_names[j].clone(),
        _ => root_name.clone(),
    };

    let mut out = String::new();
    let motions: Vec<&str> = settings.motions.iter().map(|m| m.name()).collect();
    let platform = if motions.is_empty() {
        "a fixed base (no platform motions)".to_owned()
    } else {
        format!("a platform moving it by {}", motions.join(", "))
    };
    let header = format!("{}: imported from {} by", settings.name, urdf.file());
    let about = format!(
        "For review and editing. The URDF's chain `{}` → `{}` on {platform}, every value exactly \
         as the URDF writes it: this reads to the same model as a description whose [urdf] table \
         names the chain, on the same [platform]. The platform's joints are massless and carry \
         the root link, whose inertial is the platform body: add the platform's own mass, limits \
         and delay. Movable joints off the chain are frozen at zero, like the fixed ones \
         (type = \"fixed\"): their links are merged into the link they hang from. SI units and \
         radians.",
        root.name.value, tip.name.value
    );
    out.push_str(&wrapped(&header));
    let _ = writeln!(out, "#     {}\n#", comment(settings.command));
    out.push_str(&wrapped(&about));
    let _ = writeln!(out, "\nname = \"{}\"", settings.name);
    out.push_str("gravity = [0, 0, -9.81]\n");
    let _ = writeln!(out, "\n[platform]\ndof = {}", settings.motions.len());
    out.push_str("delay = 0\n");
    let tip_entry = entry_of_link(chain.tip);
    let _ = writeln!(
        out,
        "\n[task]\nkind = \"position\"\nlink = \"{tip_entry}\"   # the entry whose frame is the URDF's link `{}`",
        comment(&tip.name.value)
    );

    for (k, m) in settings.motions.iter().enumerate() {
        if k == 0 {
            out.push_str("\n# The platform: slides along x and y, turns about z; massless.\n");
        } else {
            out.push('\n');
        }
        let _ = writeln!(
            out,
            "[[joint]]\nname = \"{}\"\ntype = \"{}\"\naxis = {}\nmass = 0",
            m.name(),
            joint_type(m.kind()),
            vector(&m.axis())
        );
    }

    let _ = writeln!(
        out,
        "\n# The root link `{}`{}: its inertial is the platform body.",
        comment(&root.name.value),
        if settings.motions.is_empty() {
            ", fixed to the world"
        } else {
            ", carried by the platform"
        }
    );
    let _ = writeln!(out, "[[joint]]\nname = \"{root_name}\"\ntype = \"fixed\"");
    body(&mut out, root.inertial.as_ref());

    let mut previous = root_name.clone();
    for (j, child) in below {
        let joint = &urdf.joints[j];
        let name = &joint_names[j];
        let moving = chain.joints.contains(&j);
        let parent = entry_of_link(urdf.tree.parent_link[j]);
        let head = Head {
            joint,
            name,
            child: &urdf.links[child].name.value,
            parent: (parent != previous).then_some(parent.as_str()),
            moving,
        };
        head.write(&mut out, urdf);
        body(&mut out, urdf.links[child].inertial.as_ref());
        if moving && let Some(l) = limits(joint.limit.as_ref(), joint.kind.value) {
            let _ = writeln!(out, "{l}");
        }
        previous = name.clone();
    }
    out
}

/// The first keys of the entry for a URDF joint.
struct Head<'a> {
    joint: &'a UrdfJoint,
    /// The entry's name.
    name: &'a str,
    /// The child link's name.
    child: &'a str,
    /// The parent entry, where it is not the entry just before.
    parent: Option<&'a str>,
    /// Whether it moves: a movable joint on the path to the tip.
    moving: bool,
}

impl Head<'_> {
    /// The comment, then `name`, `type`, `parent`, `origin` and `axis`.
    fn write(&self, out: &mut String, urdf: &Urdf) {
        let joint = self.joint;
        let kind = joint.kind.value;
        let mut note = format!(
            "`{}` ({}): `{}` → `{}`",
            joint.name.value,
            urdf.location(joint.span.start),
            joint.parent.value,
            self.child
        );
        if kind != UrdfJointKind::Fixed && !self.moving {
            let _ = write!(note, "; {} off the chain, frozen at zero", kind_name(kind));
        } else if kind == UrdfJointKind::Continuous {
            note.push_str("; continuous: revolute without position limits");
        }
        out.push('\n');
        out.push_str(&wrapped(&note));
        let model = kind.movable().filter(|_| self.moving);
        let _ = writeln!(
            out,
            "[[joint]]\nname = \"{}\"\ntype = \"{}\"",
            self.name,
            model.map_or("fixed", joint_type)
        );
        if let Some(parent) = self.parent {
            let _ = writeln!(out, "parent = \"{parent}\"");
        }
        if let Some(o) = origin(&joint.origin) {
            let _ = writeln!(out, "{o}");
        }
        if model.is_some() {
            let _ = writeln!(out, "axis = {}", vector(&values(&joint.axis)));
        }
    }
}

fn joint_type(kind: JointKind) -> &'static str {
    match kind {
        JointKind::Revolute => "revolute",
        JointKind::Prismatic => "prismatic",
    }
}
