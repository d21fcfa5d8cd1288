//! Reading the elements of a URDF: each link's and joint's values, exactly and located.

use core::ops::Range;

use roxmltree::{Document, Node};

use super::{
    Located, UrdfInertia, UrdfInertial, UrdfJoint, UrdfJointKind, UrdfLimit, UrdfLink, UrdfOrigin,
};
use crate::robot::diagnostic::Diagnostic;
use crate::robot::reader::suggest;
use crate::robot::validate::{InertiaFault, inertia_fault};
use crate::sym::{DecimalError, MAX_DECIMAL_EXPONENT, Rational};

/// What a joint says about the tree, kept even when its other values fail to read, so that the
/// tree is checked (and its problems reported) in the same run.
pub(super) struct Edge {
    pub name: Option<Located<String>>,
    pub parent: Option<Located<String>>,
    pub child: Option<Located<String>>,
    pub span: Range<usize>,
}

/// The typed robot, present only if every link and joint read without error.
pub(super) struct Robot {
    pub name: Option<Located<String>>,
    pub links: Vec<UrdfLink>,
    pub joints: Vec<UrdfJoint>,
    pub span: Range<usize>,
}

/// The result of reading a document that is XML with a `<robot>` root.
pub(super) struct Read {
    pub robot: Option<Robot>,
    /// The name of every `<link>` that has one, in file order.
    pub links: Vec<Located<String>>,
    /// One per `<joint>`, in file order.
    pub edges: Vec<Edge>,
    pub errors: Vec<Diagnostic>,
}

/// Reads a URDF document.
///
/// # Errors
/// The one diagnostic that stops reading: an XML syntax error, or a root that is not `<robot>`.
pub(super) fn read(source: &str) -> Result<Read, Vec<Diagnostic>> {
    let doc = Document::parse(source).map_err(|e| {
        let pos = e.pos();
        let at = offset_of(source, pos.row, pos.col);
        let message = e.to_string();
        let suffix = format!(" at {pos}");
        let message = message.strip_suffix(&suffix).unwrap_or(&message);
        vec![Diagnostic::new(at..at, format!("XML syntax: {message}"))]
    })?;
    let root = doc.root_element();
    if root.tag_name().name() != "robot" {
        return Err(vec![
            Diagnostic::new(
                tag_span(source, root),
                format!(
                    "the root element is <{}>, not <robot>: this is not a URDF",
                    root.tag_name().name()
                ),
            )
            .with_help("a URDF is `<robot name=\"…\">` holding <link> and <joint> elements"),
        ]);
    }
    let mut r = Reader {
        source,
        errors: Vec::new(),
    };
    let name = r.optional(root, "name").map(owned);
    let mut links = Vec::new();
    let mut joints = Vec::new();
    let mut names = Vec::new();
    let mut edges = Vec::new();
    let mut all_read = true;
    // Only the robot's own children: a <transmission> holds <joint> elements of its own.
    for node in root.children().filter(Node::is_element) {
        match node.tag_name().name() {
            "link" => {
                let link = r.link(node);
                if let Some(name) = r.optional(node, "name") {
                    names.push(owned(name));
                }
                all_read &= link.is_some();
                links.extend(link);
            }
            "joint" => {
                let (joint, edge) = r.joint(node);
                edges.push(edge);
                all_read &= joint.is_some();
                joints.extend(joint);
            }
            _ => {}
        }
    }
    Ok(Read {
        robot: all_read.then(|| Robot {
            name,
            links,
            joints,
            span: tag_span(source, root),
        }),
        links: names,
        edges,
        errors: r.errors,
    })
}

/// The byte offset of a 1-based row and column (in characters), as roxmltree reports them.
fn offset_of(source: &str, row: u32, col: u32) -> usize {
    let line_start = match row {
        0 | 1 => 0,
        _ => source
            .match_indices('\n')
            .nth(row as usize - 2)
            .map_or(source.len(), |(i, _)| i + 1),
    };
    source[line_start..]
        .char_indices()
        .nth(col.saturating_sub(1) as usize)
        .map_or(source.len(), |(i, _)| line_start + i)
}

/// The span of an element's name in its start tag (`robot` in `<robot name="r">`).
fn tag_span(source: &str, node: Node<'_, '_>) -> Range<usize> {
    let start = (node.range().start + 1).min(source.len());
    let end = source[start..]
        .find(|c: char| c.is_whitespace() || c == '/' || c == '>')
        .map_or(source.len(), |i| start + i);
    start..end
}

fn owned(value: Located<&str>) -> Located<String> {
    Located {
        value: value.value.to_owned(),
        span: value.span,
    }
}

/// The first child element named `tag`.
fn child<'a, 'i>(node: Node<'a, 'i>, tag: &str) -> Option<Node<'a, 'i>> {
    node.children()
        .find(|n| n.is_element() && n.tag_name().name() == tag)
}

/// Accumulates diagnostics while reading.
struct Reader<'s> {
    source: &'s str,
    errors: Vec<Diagnostic>,
}

impl Reader<'_> {
    fn error(&mut self, span: Range<usize>, message: impl Into<String>) {
        self.errors.push(Diagnostic::new(span, message));
    }

    /// Attribute `name` of `node` with the span of its value, if present.
    fn optional<'a>(&self, node: Node<'a, '_>, name: &str) -> Option<Located<&'a str>> {
        let attribute = node.attribute_node(name)?;
        Some(Located {
            value: attribute.value(),
            span: attribute.range_value(),
        })
    }

    /// Attribute `name` of `node`, or a "missing attribute" diagnostic naming `what`.
    fn required<'a>(
        &mut self,
        node: Node<'a, '_>,
        name: &str,
        what: &str,
    ) -> Option<Located<&'a str>> {
        let value = self.optional(node, name);
        if value.is_none() {
            self.error(
                tag_span(self.source, node),
                format!("missing attribute `{name}` in {what}"),
            );
        }
        value
    }

    /// One number, exactly from its decimal text.
    fn number(&mut self, text: &str, span: Range<usize>, what: &str) -> Option<Rational> {
        // `parse_decimal` accepts TOML's digit separators; XML numbers have none.
        let parsed = if text.contains('_') {
            Err(DecimalError::Syntax(text.to_owned()))
        } else {
            Rational::parse_decimal(text)
        };
        match parsed {
            Ok(v) => Some(v),
            Err(DecimalError::Exponent(_)) => {
                self.error(
                    span,
                    format!("{what} ({text}) has an exponent beyond ±{MAX_DECIMAL_EXPONENT}"),
                );
                None
            }
            Err(DecimalError::Syntax(_)) => {
                self.error(span, format!("{what} ({text}) is not a decimal number"));
                None
            }
        }
    }

    /// The number held by an attribute (surrounding whitespace allowed).
    fn scalar(&mut self, attribute: Located<&str>, what: &str) -> Option<Located<Rational>> {
        let words = self.words(&attribute);
        let [(text, span)] = &words[..] else {
            let message = format!("{what} must be one number, found {}", words.len());
            self.error(attribute.span, message);
            return None;
        };
        let (text, span) = (*text, span.clone());
        let value = self.number(text, span.clone(), what)?;
        Some(Located { value, span })
    }

    /// The three numbers of a vector attribute such as `xyz="0 0 0.089159"`, each located.
    fn vec3(&mut self, attribute: Located<&str>, what: &str) -> Option<[Located<Rational>; 3]> {
        let words = self.words(&attribute);
        if words.len() != 3 {
            let message = format!("{what} must have 3 numbers, found {}", words.len());
            self.error(attribute.span, message);
            return None;
        }
        let mut out = Vec::with_capacity(3);
        for (i, (text, span)) in words.into_iter().enumerate() {
            let value = self.number(text, span.clone(), &format!("{what}[{i}]"));
            out.push(value.map(|value| Located { value, span }));
        }
        let [x, y, z]: [Option<Located<Rational>>; 3] = out.try_into().ok()?;
        Some([x?, y?, z?])
    }

    /// The whitespace-separated words of an attribute value with their spans. When the value
    /// was decoded from entities its text differs from the source and every word gets the
    /// whole value's span.
    fn words<'a>(&self, attribute: &Located<&'a str>) -> Vec<(&'a str, Range<usize>)> {
        let text = attribute.value;
        let exact = self.source.get(attribute.span.clone()) == Some(text);
        let mut out = Vec::new();
        let mut start = None;
        for (i, c) in text
            .char_indices()
            .chain(core::iter::once((text.len(), ' ')))
        {
            match (start, c.is_whitespace()) {
                (None, false) => start = Some(i),
                (Some(s), true) => {
                    let span = if exact {
                        attribute.span.start + s..attribute.span.start + i
                    } else {
                        attribute.span.clone()
                    };
                    out.push((&text[s..i], span));
                    start = None;
                }
                _ => {}
            }
        }
        out
    }

    /// A vector attribute of `node`, or `default` located at `node` when absent.
    fn vec3_or(
        &mut self,
        node: Node<'_, '_>,
        name: &str,
        what: &str,
        default: [i64; 3],
    ) -> Option<[Located<Rational>; 3]> {
        match self.optional(node, name) {
            Some(attribute) => self.vec3(attribute, &format!("{name} of {what}")),
            None => Some(default.map(|v| Located {
                value: Rational::from(v),
                span: tag_span(self.source, node),
            })),
        }
    }

    /// The `<origin>` child of `node`; zeros located at `node` when absent.
    fn origin(&mut self, node: Node<'_, '_>, what: &str) -> Option<UrdfOrigin> {
        let origin = child(node, "origin").unwrap_or(node);
        let xyz = self.vec3_or(origin, "xyz", what, [0, 0, 0]);
        let rpy = self.vec3_or(origin, "rpy", what, [0, 0, 0]);
        Some(UrdfOrigin {
            xyz: xyz?,
            rpy: rpy?,
        })
    }

    fn link(&mut self, node: Node<'_, '_>) -> Option<UrdfLink> {
        let name = self.required(node, "name", "<link>").map(owned);
        let what = match &name {
            Some(n) => format!("link `{}`", n.value),
            None => "an unnamed link".to_owned(),
        };
        let inertial = match child(node, "inertial") {
            None => Some(None),
            Some(n) => self.inertial(n, &what).map(Some),
        };
        Some(UrdfLink {
            name: name?,
            inertial: inertial?,
            span: node.range(),
        })
    }

    fn inertial(&mut self, node: Node<'_, '_>, what: &str) -> Option<UrdfInertial> {
        let origin = self.origin(node, &format!("the inertial origin of {what}"));
        let mass = self.element(node, "mass", what).and_then(|m| {
            let attribute = self.required(m, "value", &format!("the <mass> of {what}"))?;
            let mass = self.scalar(attribute, &format!("mass of {what}"))?;
            if mass.value.signum() < 0 {
                let text = self.source.get(mass.span.clone()).unwrap_or("").to_owned();
                self.errors.push(
                    Diagnostic::new(mass.span, format!("mass of {what} must be ≥ 0, got {text}"))
                        .with_help("masses are in kg"),
                );
                return None;
            }
            Some(mass)
        });
        let inertia = self
            .element(node, "inertia", what)
            .and_then(|i| self.inertia(i, what));
        Some(UrdfInertial {
            origin: origin?,
            mass: mass?,
            inertia: inertia?,
        })
    }

    /// A required child element.
    fn element<'a, 'i>(
        &mut self,
        node: Node<'a, 'i>,
        tag: &str,
        what: &str,
    ) -> Option<Node<'a, 'i>> {
        let found = child(node, tag);
        if found.is_none() {
            let parent = node.tag_name().name();
            self.error(
                tag_span(self.source, node),
                format!("missing <{tag}> in the <{parent}> of {what}"),
            );
        }
        found
    }

    fn inertia(&mut self, node: Node<'_, '_>, what: &str) -> Option<UrdfInertia> {
        let entry = |r: &mut Self, key: &str| {
            let attribute = r.required(node, key, &format!("the <inertia> of {what}"))?;
            r.scalar(attribute, &format!("{key} of {what}"))
        };
        let ixx = entry(self, "ixx");
        let ixy = entry(self, "ixy");
        let ixz = entry(self, "ixz");
        let iyy = entry(self, "iyy");
        let iyz = entry(self, "iyz");
        let izz = entry(self, "izz");
        let inertia = UrdfInertia {
            ixx: ixx?,
            ixy: ixy?,
            ixz: ixz?,
            iyy: iyy?,
            iyz: iyz?,
            izz: izz?,
        };
        let span = tag_span(self.source, node);
        let fault = match inertia_fault(&inertia.tensor()) {
            None => return Some(inertia),
            Some(fault) => fault,
        };
        let d = match fault {
            InertiaFault::NotPsd => Diagnostic::new(
                span,
                format!("the inertia of {what} is not positive semi-definite"),
            )
            .with_help("ixx … izz are the tensor about the centre of mass in the inertial frame, kg·m²; ixy, ixz, iyz are its off-diagonal entries, with their sign"),
            InertiaFault::Triangle => Diagnostic::new(
                span,
                format!("the inertia of {what} violates the triangle inequality"),
            )
            .with_help("no rigid body has principal moments with I1 + I2 < I3"),
        };
        self.errors.push(d);
        None
    }

    fn joint(&mut self, node: Node<'_, '_>) -> (Option<UrdfJoint>, Edge) {
        let name = self.required(node, "name", "<joint>").map(owned);
        let what = match &name {
            Some(n) => format!("joint `{}`", n.value),
            None => "an unnamed joint".to_owned(),
        };
        let kind = self
            .required(node, "type", &what)
            .and_then(|t| self.joint_kind(t));
        let link_of = |r: &mut Self, tag: &str| {
            let element = r.element(node, tag, &what)?;
            r.required(element, "link", &format!("the <{tag}> of {what}"))
                .map(owned)
        };
        let parent = link_of(self, "parent");
        let child_link = link_of(self, "child");
        let origin = self.origin(node, &what);
        let axis = match child(node, "axis") {
            // urdfdom leaves an <axis> without xyz at zero; the URDF default is meant instead.
            Some(axis) => self.vec3_or(axis, "xyz", &format!("the axis of {what}"), [1, 0, 0]),
            None => Some([1i64, 0, 0].map(|v| Located {
                value: Rational::from(v),
                span: tag_span(self.source, node),
            })),
        };
        let axis = axis.and_then(|axis| {
            let fixed = kind.as_ref().is_some_and(|k| k.value == UrdfJointKind::Fixed);
            if !fixed && axis.iter().all(|c| c.value.is_zero()) {
                let span = axis[0].span.start..axis[2].span.end;
                self.errors.push(
                    Diagnostic::new(span, format!("the axis of {what} is zero"))
                        .with_help("the axis is a direction in the joint frame, such as \"0 0 1\"; without <axis> it is (1, 0, 0)"),
                );
                return None;
            }
            Some(axis)
        });
        let limit = match child(node, "limit") {
            None => Some(None),
            Some(limit) => self.limit(limit, &what).map(Some),
        };
        let edge = Edge {
            name: name.clone(),
            parent: parent.clone(),
            child: child_link.clone(),
            span: node.range(),
        };
        let joint = (|| {
            Some(UrdfJoint {
                name: name?,
                kind: kind?,
                parent: parent?,
                child: child_link?,
                origin: origin?,
                axis: axis?,
                limit: limit?,
                span: node.range(),
            })
        })();
        (joint, edge)
    }

    fn joint_kind(&mut self, text: Located<&str>) -> Option<Located<UrdfJointKind>> {
        const KINDS: [(&str, UrdfJointKind); 4] = [
            ("revolute", UrdfJointKind::Revolute),
            ("continuous", UrdfJointKind::Continuous),
            ("prismatic", UrdfJointKind::Prismatic),
            ("fixed", UrdfJointKind::Fixed),
        ];
        if let Some(&(_, value)) = KINDS.iter().find(|(n, _)| *n == text.value) {
            return Some(Located {
                value,
                span: text.span,
            });
        }
        let d = if matches!(text.value, "floating" | "planar") {
            Diagnostic::new(text.span, format!("unsupported joint type \"{}\"", text.value))
                .with_help("mmgen reads revolute, continuous, prismatic and fixed joints; a moving base is the description's [platform]")
        } else {
            let names = KINDS.map(|(n, _)| n);
            let d = Diagnostic::new(
                text.span,
                format!(
                    "unknown joint type \"{}\", expected \"revolute\", \"continuous\", \"prismatic\" or \"fixed\"",
                    text.value
                ),
            );
            match suggest(text.value, &names) {
                Some(s) => d.with_help(format!("did you mean \"{s}\"?")),
                None => d,
            }
        };
        self.errors.push(d);
        None
    }

    fn limit(&mut self, node: Node<'_, '_>, what: &str) -> Option<UrdfLimit> {
        let entry = |r: &mut Self, key: &str| match r.optional(node, key) {
            None => Some(None),
            Some(attribute) => r
                .scalar(attribute, &format!("limit {key} of {what}"))
                .map(Some),
        };
        let lower = entry(self, "lower");
        let upper = entry(self, "upper");
        let velocity = entry(self, "velocity");
        let effort = entry(self, "effort");
        Some(UrdfLimit {
            lower: lower?,
            upper: upper?,
            velocity: velocity?,
            effort: effort?,
        })
    }
}
