//! One `[[joint]]` table → an [`Entry`]: a DH row or a joint given the URDF way (`origin`,
//! `axis`), or a fixed joint; the body it carries (with an optional inertial frame rotation),
//! its limits and friction; and the reading of constant angles.
//!
//! Constant angles are exact ([`Angles::angle`]): quarter turns as integers, angles within 10⁻⁶
//! of one as that quarter turn (noted for `mmgen check`), any other as a constant-angle symbol.

use super::assemble::Entry;
use super::draft::JointSpans;
use super::frames::{self, TooManyAngles};
use super::model::*;
use super::reader::{Reader, Table, Value};
use super::validate;
use crate::sym::matrix::{Mat3, mat_mul, transpose};
use crate::sym::{MAX_CONSTANT_ANGLES, Rational};

/// The keys of a `[[joint]]` table.
pub(crate) const JOINT_KEYS: &[&str] = &[
    "name",
    "type",
    "alpha",
    "a",
    "theta",
    "d",
    "origin",
    "axis",
    "parent",
    "mass",
    "com",
    "inertia",
    "inertia_rpy",
    "limits",
    "friction",
];

fn nonneg(v: &Rational) -> bool {
    v.signum() >= 0
}

fn positive(v: &Rational) -> bool {
    v.signum() > 0
}

/// How to write `k · π/2` in a description.
fn quarter_turn_text(k: i64) -> String {
    match k {
        0 => "0".into(),
        1 => "\"pi/2\"".into(),
        -1 => "\"-pi/2\"".into(),
        2 => "\"pi\"".into(),
        -2 => "\"-pi\"".into(),
        k if k % 2 == 0 => format!("\"{}*pi\"", k / 2),
        k => format!("\"{k}*pi/2\""),
    }
}

impl Reader<'_> {
    /// A constant angle: exact (see the module documentation). Whole degrees written as radians
    /// (`90`) are refused with a hint.
    pub(crate) fn angle(&mut self, value: &Value<'_>, what: &str) -> Option<ConstAngle> {
        let exact = self.exact(value, what)?;
        let x = exact.to_f64();
        if exact.pi_power == 0 && [90.0, 180.0, 270.0, -90.0, -180.0, -270.0].contains(&x) {
            let literal = self
                .source
                .get(value.span())
                .unwrap_or("")
                .trim()
                .to_owned();
            self.errors.push(
                super::diagnostic::Diagnostic::new(
                    value.span(),
                    format!("{what} is {literal} rad, which looks like degrees"),
                )
                .with_help(format!(
                    "angles are in radians: did you mean {}?",
                    quarter_turn_text((x / 90.0) as i64)
                )),
            );
            return None;
        }
        let location = self.location(value.span().start);
        match self.angles.angle(&exact, || location, || what.to_owned()) {
            Ok(a) => Some(a),
            Err(TooManyAngles) => {
                self.too_many_angles(value.span());
                None
            }
        }
    }

    fn too_many_angles(&mut self, span: core::ops::Range<usize>) {
        self.errors.push(
            super::diagnostic::Diagnostic::new(
                span,
                format!(
                    "more than {MAX_CONSTANT_ANGLES} distinct constant angles that are not multiples of π/2"
                ),
            )
            .with_help("each such angle is a symbol of the exact model, and the keys hold 8; angles within 1e-6 of a quarter turn do not count"),
        );
    }

    /// `{ xyz = [x, y, z], rpy = [r, p, y] }` (each defaulting to zeros): `Trans(xyz)·Rz(y)Ry(p)Rx(r)`.
    pub(crate) fn origin(&mut self, value: &Value<'_>, what: &str) -> Option<Frame> {
        let t = self.table(value, format!("the origin of {what}"), &["xyz", "rpy"])?;
        let xyz = match t.get("xyz") {
            Some(v) => self.vec3(v, &format!("origin xyz of {what}")),
            None => Some(Default::default()),
        };
        let rpy = match t.get("rpy") {
            Some(v) => {
                let names = ["roll", "pitch", "yaw"];
                let mut k = 0;
                self.list(v, &format!("origin rpy of {what}"), 3, |r, v, _| {
                    let name = names[k.min(2)];
                    k += 1;
                    r.angle(v, &format!("the {name} of {what}"))
                })
            }
            None => Some(vec![ConstAngle::default(); 3]),
        };
        let (xyz, rpy) = (xyz?, rpy?);
        Some(
            frames::translation(crate::sym::matrix::constant_vec(&xyz))
                .then(&frames::rotation(frames::rpy(rpy[0], rpy[1], rpy[2]))),
        )
    }

    /// A joint axis `[x, y, z]` (any non-zero direction): the rotation taking z to it.
    pub(crate) fn axis(&mut self, value: &Value<'_>, what: &str) -> Option<Mat3> {
        let axis = self.vec3(value, &format!("the axis of {what}"))?;
        if axis.iter().all(Rational::is_zero) {
            self.errors.push(
                super::diagnostic::Diagnostic::new(
                    value.span(),
                    format!("the axis of {what} is zero"),
                )
                .with_help(
                    "give the direction the joint turns about or slides along, e.g. [0, 0, 1]",
                ),
            );
            return None;
        }
        let location = self.location(value.span().start);
        match self.angles.axis_frame(&axis, &|| location.clone()) {
            Ok(m) => Some(m),
            Err(TooManyAngles) => {
                self.too_many_angles(value.span());
                None
            }
        }
    }
}

/// The body of a joint table: `mass`, `com`, `inertia` about the centre of mass in the link's
/// axes, or in axes rotated by `inertia_rpy` (as a URDF inertial origin's rpy).
pub(crate) fn read_link(r: &mut Reader<'_>, t: &Table<'_, '_>, what: &str) -> Option<Link> {
    let mass_value = t.require(r, "mass")?;
    let mass = r.rational_where(mass_value, &format!("mass of {what}"), "≥ 0", nonneg);
    let com = match t.get("com") {
        Some(v) => r.vec3(v, &format!("centre of mass of {what}")),
        None => Some(Default::default()),
    };
    let inertia = match t.get("inertia") {
        Some(v) => read_inertia(r, v, what),
        None => Some(Inertia::default()),
    };
    let mass = mass?;
    if mass.is_zero()
        && let (Some(v), Some(i)) = (t.get("inertia"), &inertia)
        && *i != Inertia::default()
    {
        r.errors.push(
            super::diagnostic::Diagnostic::new(v.span(), format!("{what} has zero mass but a non-zero inertia"))
                .with_help("a rigid body without mass has no rotational inertia; give the link its mass or drop `inertia`"),
        );
        return None;
    }
    if positive(&mass) {
        for key in ["com", "inertia"] {
            if t.get(key).is_none() {
                r.errors.push(
                    super::diagnostic::Diagnostic::new(
                        mass_value.span(),
                        format!("{what} has mass but no `{key}`"),
                    )
                    .with_help(format!("give `{key}` for every link with a non-zero mass")),
                );
            }
        }
    }
    let rotation = match t.get("inertia_rpy") {
        Some(v) => {
            let names = ["roll", "pitch", "yaw"];
            let mut k = 0;
            let rpy = r.list(v, &format!("inertia_rpy of {what}"), 3, |r, v, _| {
                let name = names[k.min(2)];
                k += 1;
                r.angle(v, &format!("the inertia {name} of {what}"))
            })?;
            Some(frames::rpy(rpy[0], rpy[1], rpy[2]))
        }
        None => None,
    };
    let mut link = Link::new(mass, &com?, &inertia?);
    if let Some(rot) = rotation {
        link.inertia = mat_mul(&mat_mul(&rot, &link.inertia), &transpose(&rot));
    }
    Some(link)
}

pub(crate) fn read_inertia(r: &mut Reader<'_>, value: &Value<'_>, what: &str) -> Option<Inertia> {
    let t = r.table(
        value,
        format!("the inertia of {what}"),
        &["xx", "yy", "zz", "xy", "xz", "yz"],
    )?;
    let get = |r: &mut Reader<'_>, key: &str, required: bool| -> Option<Rational> {
        let v = if required {
            t.require(r, key)?
        } else {
            match t.get(key) {
                Some(v) => v,
                None => return Some(Rational::ZERO),
            }
        };
        r.rational(v, &format!("inertia {key} of {what}"))
    };
    let xx = get(r, "xx", true);
    let yy = get(r, "yy", true);
    let zz = get(r, "zz", true);
    let xy = get(r, "xy", false);
    let xz = get(r, "xz", false);
    let yz = get(r, "yz", false);
    let inertia = Inertia {
        xx: xx?,
        yy: yy?,
        zz: zz?,
        xy: xy?,
        xz: xz?,
        yz: yz?,
    };
    validate::inertia(r, &inertia, value.span(), what).then_some(inertia)
}

pub(super) fn read_limits(r: &mut Reader<'_>, value: &Value<'_>, what: &str) -> Option<Limits> {
    let t = r.table(
        value,
        format!("the limits of {what}"),
        &["lower", "upper", "velocity", "acceleration", "torque"],
    )?;
    let mut position_ok = true;
    let mut position = |r: &mut Reader<'_>, key: &str| match t.get(key) {
        Some(v) => {
            // Position limits may hold π too ("-pi/2").
            let x = r.exact(v, &format!("{key} position limit of {what}"));
            position_ok &= x.is_some();
            x.map(|x| (x, v.span()))
        }
        None => None,
    };
    let lower = position(r, "lower");
    let upper = position(r, "upper");
    if let (Some((lo, _)), Some((hi, span))) = (&lower, &upper)
        && lo.to_f64() > hi.to_f64()
    {
        r.error(
            span.clone(),
            format!("the position limits of {what} have lower > upper"),
        );
        position_ok = false;
    }
    let mut ok = true;
    let mut get = |r: &mut Reader<'_>, key: &str| match t.get(key) {
        Some(v) => {
            // Limits may hold π ("pi/2" rad/s): they only ever become f64 constants.
            let x = r.exact_where(v, &format!("{key} limit of {what}"), "≥ 0", nonneg);
            ok &= x.is_some();
            x
        }
        None => None,
    };
    let limits = Limits {
        lower: lower.map(|(x, _)| x),
        upper: upper.map(|(x, _)| x),
        velocity: get(r, "velocity"),
        acceleration: get(r, "acceleration"),
        torque: get(r, "torque"),
    };
    (ok && position_ok).then_some(limits)
}

fn read_friction(r: &mut Reader<'_>, value: &Value<'_>, what: &str) -> Option<Friction> {
    let t = r.table(
        value,
        format!("the friction of {what}"),
        &["kv", "ks", "kl"],
    )?;
    let kv = r.optional_rational(
        &t,
        "kv",
        &format!("friction kv of {what}"),
        "≥ 0",
        nonneg,
        Rational::ZERO,
    );
    let ks = r.optional_rational(
        &t,
        "ks",
        &format!("friction ks of {what}"),
        "≥ 0",
        nonneg,
        Rational::ZERO,
    );
    let kl = r.optional_rational(
        &t,
        "kl",
        &format!("friction kl of {what}"),
        "≥ 0",
        nonneg,
        Rational::ZERO,
    );
    Some(Friction {
        kv: kv?,
        ks: ks?,
        kl: kl?,
    })
}

/// Reads one `[[joint]]` table into an entry; `earlier` names the entries before it (for
/// `parent`). Also returns its name when that read, even if the joint as a whole did not.
pub(crate) fn read_joint(
    r: &mut Reader<'_>,
    value: &Value<'_>,
    index: usize,
    earlier: &[String],
) -> (Option<Entry>, JointSpans, Option<String>) {
    let mut spans = JointSpans {
        table: value.span(),
        ..Default::default()
    };
    let fallback = format!("joint {}", index + 1);
    let Some(t) = r.table(value, format!("[[joint]] {}", index + 1), JOINT_KEYS) else {
        return (None, spans, None);
    };
    spans.table = t.header_span(r.source);
    let name = match t.get("name") {
        Some(v) => {
            spans.name = Some(v.span());
            match r.string(v, "joint name") {
                Some(s) if super::schema::is_identifier(s, false) => Some(s.to_owned()),
                Some(s) => {
                    r.error(
                        v.span(),
                        format!(
                            "joint name \"{s}\" must be an identifier ([A-Za-z_][A-Za-z0-9_]*)"
                        ),
                    );
                    None
                }
                None => None,
            }
        }
        None => Some(format!("q{}", index + 1)),
    };
    let name_read = name.clone();
    let what = match &name {
        Some(n) => format!("joint `{n}`"),
        None => fallback,
    };
    let kind = t.require(r, "type").and_then(|v| {
        spans.kind = Some(v.span());
        r.choice(
            v,
            "joint type",
            &[
                ("revolute", Some(JointKind::Revolute)),
                ("prismatic", Some(JointKind::Prismatic)),
                ("fixed", None),
            ],
        )
    });
    let fixed = kind == Some(None);
    let urdf_way = fixed || t.get("origin").is_some() || t.get("axis").is_some();
    let geometry = if urdf_way {
        read_frames(r, &t, &what, fixed)
    } else {
        read_dh(r, &t, &what, &mut spans)
    };
    let parent = match t.get("parent") {
        Some(v) => r.string(v, "joint parent").and_then(|p| {
            let found = earlier.iter().position(|n| n == p);
            if found.is_none() {
                let names: Vec<&str> = earlier.iter().map(String::as_str).collect();
                let mut d = super::diagnostic::Diagnostic::new(
                    v.span(),
                    format!("the parent of {what} is \"{p}\", but no earlier joint has that name"),
                );
                d = match super::reader::suggest(p, &names) {
                    Some(s) => d.with_help(format!("did you mean \"{s}\"?")),
                    None => d.with_help("a parent is a joint listed before this one"),
                };
                r.errors.push(d);
            }
            found.map(Some)
        }),
        None => Some(index.checked_sub(1)),
    };
    let body = read_link(r, &t, &what);
    for key in ["limits", "friction"] {
        if fixed && let Some(v) = t.get(key) {
            r.error(v.span(), format!("{what} is fixed: it has no `{key}`"));
        }
    }
    let limits = match t.get("limits") {
        Some(v) => read_limits(r, v, &what),
        None => Some(Limits::default()),
    };
    let friction = match t.get("friction") {
        Some(v) => read_friction(r, v, &what).map(Some),
        None => Some(None),
    };
    let entry = (|| {
        Some(Entry {
            name: name?,
            kind: kind?,
            geometry: geometry?,
            parent: parent?,
            body: body?,
            limits: limits?,
            friction: friction?,
        })
    })();
    (entry, spans, name_read)
}

/// A DH row: `alpha`, `a`, `theta`, `d`, all required.
fn read_dh(
    r: &mut Reader<'_>,
    t: &Table<'_, '_>,
    what: &str,
    spans: &mut JointSpans,
) -> Option<Geometry> {
    let alpha = t.require(r, "alpha").and_then(|v| {
        spans.alpha = Some(v.span());
        r.angle(v, &format!("alpha of {what}"))
    });
    let a = t
        .require(r, "a")
        .and_then(|v| r.rational(v, &format!("a of {what}")));
    let theta = t
        .require(r, "theta")
        .and_then(|v| r.angle(v, &format!("theta of {what}")));
    let d = t
        .require(r, "d")
        .and_then(|v| r.rational(v, &format!("d of {what}")));
    Some(Geometry::Dh(Dh {
        alpha: alpha?,
        a: a?,
        theta: theta?,
        d: d?,
    }))
}

/// A joint the URDF way: `origin` (default: the identity) and, for a movable joint, `axis`:
/// `before = origin · A`, `after = Aᵀ` with A taking z to the axis, so that the joint turns
/// about (slides along) the axis in its own frame and the link frame is the joint frame.
fn read_frames(r: &mut Reader<'_>, t: &Table<'_, '_>, what: &str, fixed: bool) -> Option<Geometry> {
    let mut ok = true;
    for key in ["alpha", "a", "theta", "d"] {
        if let Some(v) = t.get(key) {
            r.errors.push(
                super::diagnostic::Diagnostic::new(
                    v.span(),
                    format!("`{key}` is a DH parameter, but {what} is given by `origin`/`axis`"),
                )
                .with_help("give a joint either as a DH row (alpha, a, theta, d) or the URDF way (origin, axis)"),
            );
            ok = false;
        }
    }
    let origin = match t.get("origin") {
        Some(v) => r.origin(v, what),
        None => Some(Frame::identity()),
    };
    let axis = match (t.get("axis"), fixed) {
        (Some(v), true) => {
            r.error(v.span(), format!("{what} is fixed: it has no `axis`"));
            None
        }
        (None, true) => Some(None),
        (Some(v), false) => r.axis(v, what).map(Some),
        (None, false) => {
            r.errors.push(
                super::diagnostic::Diagnostic::new(
                    t.header_span(r.source),
                    format!("{what} has an `origin` but no `axis`"),
                )
                .with_help("give the direction it turns about or slides along in its own frame, e.g. axis = [0, 0, 1]"),
            );
            None
        }
    };
    let (origin, axis) = (origin?, axis?);
    if !ok {
        return None;
    }
    Some(match axis {
        None => Geometry::Frames {
            before: origin,
            after: Frame::identity(),
        },
        Some(a) => Geometry::Frames {
            before: origin.then(&frames::rotation(a.clone())),
            after: frames::rotation(transpose(&a)),
        },
    })
}
