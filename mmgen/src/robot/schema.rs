//! The description's layout: which tables and keys exist, their types and defaults. Reads the
//! spanned TOML tree into the model, checking each value on its own as it goes; the rules that
//! relate several values live in [`super::validate`].

use core::ops::Range;

use toml::de::{DeTable, DeValue};

use super::draft::{Draft, JointSpans, Spans};
use super::exact::Exact;
use super::model::*;
use super::reader::{Reader, Table, Value, entries};
use super::validate;
use crate::sym::Rational;

const TOP_KEYS: &[&str] = &[
    "name",
    "dh",
    "gravity",
    "base",
    "platform",
    "arm",
    "task",
    "controller",
    "joint",
];
const JOINT_KEYS: &[&str] = &[
    "name", "type", "alpha", "a", "theta", "d", "mass", "com", "inertia", "limits", "friction",
];

/// The default `num / den` of a value the description may leave out.
#[allow(
    clippy::expect_used,
    reason = "called with literal constants only, all with non-zero denominators"
)]
fn constant(num: i128, den: i128) -> Rational {
    Rational::new(num, den).expect("a non-zero denominator")
}

fn nonneg(v: &Rational) -> bool {
    v.signum() >= 0
}

fn positive(v: &Rational) -> bool {
    v.signum() > 0
}

fn is_identifier(s: &str, lowercase_only: bool) -> bool {
    let mut chars = s.chars();
    let first_ok = |c: char| {
        if lowercase_only {
            c.is_ascii_lowercase()
        } else {
            c.is_ascii_alphabetic() || c == '_'
        }
    };
    chars.next().is_some_and(first_ok)
        && chars.all(|c| {
            c.is_ascii_digit()
                || c == '_'
                || if lowercase_only {
                    c.is_ascii_lowercase()
                } else {
                    c.is_ascii_alphabetic()
                }
        })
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
    /// A constant angle, which must be an exact multiple of π/2.
    fn angle(&mut self, value: &Value<'_>, what: &str) -> Option<QuarterTurns> {
        let Exact { value: v, pi_power } = self.exact(value, what)?;
        if v.is_zero() {
            return Some(QuarterTurns::default());
        }
        if pi_power == 1
            && let Some(k) = (&v * &Rational::integer(2)).integer_rem_euclid(4)
        {
            return Some(QuarterTurns::new(i64::from(k)));
        }
        let literal = self
            .source
            .get(value.span())
            .unwrap_or("")
            .trim()
            .to_owned();
        let x = Exact { value: v, pi_power }.to_f64();
        let k = (x / core::f64::consts::FRAC_PI_2).round();
        let help = if pi_power == 0 && [90.0, 180.0, 270.0, -90.0, -180.0, -270.0].contains(&x) {
            format!(
                "angles are in radians: did you mean {}?",
                quarter_turn_text((x / 90.0) as i64)
            )
        } else if (x - k * core::f64::consts::FRAC_PI_2).abs() < 1e-3 && k.abs() < 1e6 {
            format!(
                "write {} to give the exact angle",
                quarter_turn_text(k as i64)
            )
        } else {
            "constant angles must be multiples of π/2 so that their sine and cosine are exact"
                .into()
        };
        self.errors.push(
            super::diagnostic::Diagnostic::new(
                value.span(),
                format!("{what} must be an exact multiple of π/2, got {literal}"),
            )
            .with_help(help),
        );
        None
    }

    /// A gain given as one number for every entry or as a list of `len` entries.
    fn gains(
        &mut self,
        value: &Value<'_>,
        what: &str,
        len: usize,
        per: &str,
        rule: &str,
        ok: fn(&Rational) -> bool,
    ) -> Option<Vec<Rational>> {
        if let DeValue::Array(items) = value.get_ref() {
            if items.len() != len {
                self.errors.push(
                    super::diagnostic::Diagnostic::new(
                        value.span(),
                        format!("{what} must have {len} {}, found {}", entries(len), items.len()),
                    )
                    .with_help(format!("{what} is one number for all {len} {}, or a list with one entry each ({per})", entries(len))),
                );
                return None;
            }
            self.list(value, what, len, |r, v, w| r.rational_where(v, w, rule, ok))
        } else {
            let v = self.rational_where(value, what, rule, ok)?;
            Some(vec![v; len])
        }
    }

    fn rational_key(
        &mut self,
        table: &Table<'_, '_>,
        key: &str,
        what: &str,
        rule: &str,
        ok: fn(&Rational) -> bool,
    ) -> Option<Rational> {
        let value = table.require(self, key)?;
        self.rational_where(value, what, rule, ok)
    }

    fn optional_rational(
        &mut self,
        table: &Table<'_, '_>,
        key: &str,
        what: &str,
        rule: &str,
        ok: fn(&Rational) -> bool,
        default: Rational,
    ) -> Option<Rational> {
        match table.get(key) {
            Some(v) => self.rational_where(v, what, rule, ok),
            None => Some(default),
        }
    }
}

fn read_base(r: &mut Reader<'_>, value: &Value<'_>) -> Option<Base> {
    let t = r.table(value, "[base]", &["rotation", "translation"])?;
    let mut base = Base::default();
    let mut ok = true;
    if let Some(v) = t.get("rotation") {
        let rows = r.list(v, "base rotation", 3, |r, row, w| r.vec3(row, w));
        match rows {
            Some(rows) => {
                let Ok::<[[Rational; 3]; 3], _>(rotation) = rows.try_into() else {
                    return None;
                };
                ok &= validate::rotation(r, &rotation, v.span());
                base.rotation = rotation;
            }
            None => ok = false,
        }
    }
    if let Some(v) = t.get("translation") {
        match r.vec3(v, "base translation") {
            Some(x) => base.translation = x,
            None => ok = false,
        }
    }
    ok.then_some(base)
}

fn read_link(r: &mut Reader<'_>, t: &Table<'_, '_>, what: &str) -> Option<Link> {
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
    Some(Link {
        mass,
        com: com?,
        inertia: inertia?,
    })
}

fn read_inertia(r: &mut Reader<'_>, value: &Value<'_>, what: &str) -> Option<Inertia> {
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

fn read_limits(r: &mut Reader<'_>, value: &Value<'_>, what: &str) -> Option<Limits> {
    let t = r.table(
        value,
        format!("the limits of {what}"),
        &["velocity", "acceleration", "torque"],
    )?;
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
        velocity: get(r, "velocity"),
        acceleration: get(r, "acceleration"),
        torque: get(r, "torque"),
    };
    ok.then_some(limits)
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

/// Reads one joint; also returns its name when that read, even if the joint as a whole did not.
fn read_joint(
    r: &mut Reader<'_>,
    value: &Value<'_>,
    index: usize,
) -> (Option<Joint>, JointSpans, Option<String>) {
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
                Some(s) if is_identifier(s, false) => Some(s.to_owned()),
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
                ("revolute", JointKind::Revolute),
                ("prismatic", JointKind::Prismatic),
            ],
        )
    });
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
    let link = read_link(r, &t, &what);
    let limits = match t.get("limits") {
        Some(v) => read_limits(r, v, &what),
        None => Some(Limits::default()),
    };
    let friction = match t.get("friction") {
        Some(v) => read_friction(r, v, &what).map(Some),
        None => Some(None),
    };
    let joint = (|| {
        Some(Joint {
            name: name?,
            kind: kind?,
            alpha: alpha?,
            a: a?,
            theta: theta?,
            d: d?,
            link: link?,
            limits: limits?,
            friction: friction?,
        })
    })();
    (joint, spans, name_read)
}

fn read_controller(
    r: &mut Reader<'_>,
    value: Option<&Value<'_>>,
    task_dim: usize,
    n: usize,
) -> Option<Controller> {
    // The thesis's values (chapter 5) where the description gives none.
    let thesis = Rational::integer;
    let mut c = Controller {
        kp: vec![thesis(1000); task_dim],
        kd: vec![thesis(160); task_dim],
        kn: vec![Rational::ONE; n],
        rate: thesis(500),
        obstacles: Obstacles {
            d_soi: constant(2, 5),
            k_s: constant(1, 10),
        },
        weight: WeightLaw {
            a: Rational::ZERO,
            b: Rational::ONE,
            c: Rational::ZERO,
        },
    };
    let Some(value) = value else { return Some(c) };
    let t = r.table(
        value,
        "[controller]",
        &["kp", "kd", "kn", "rate", "obstacles", "weight"],
    )?;
    let mut ok = true;
    let mut set = |target: &mut Vec<Rational>, x: Option<Vec<Rational>>| match x {
        Some(x) => *target = x,
        None => ok = false,
    };
    if let Some(v) = t.get("kp") {
        set(
            &mut c.kp,
            r.gains(v, "kp", task_dim, "one per task dimension", "> 0", positive),
        );
    }
    if let Some(v) = t.get("kd") {
        set(
            &mut c.kd,
            r.gains(v, "kd", task_dim, "one per task dimension", "> 0", positive),
        );
    }
    if let Some(v) = t.get("kn") {
        set(
            &mut c.kn,
            r.gains(v, "kn", n, "one per joint", "≥ 0", nonneg),
        );
    }
    if let Some(v) = t.get("rate") {
        match r.rational_where(v, "controller rate", "> 0", positive) {
            Some(x) => c.rate = x,
            None => ok = false,
        }
    }
    if let Some(v) = t.get("obstacles") {
        match r.table(v, "[controller.obstacles]", &["d_soi", "k_s"]) {
            Some(o) => {
                let d_soi = r.rational_key(&o, "d_soi", "d_soi", "> 0", positive);
                let k_s = r.rational_key(&o, "k_s", "k_s", "≥ 0", nonneg);
                match (d_soi, k_s) {
                    (Some(d_soi), Some(k_s)) => c.obstacles = Obstacles { d_soi, k_s },
                    _ => ok = false,
                }
            }
            None => ok = false,
        }
    }
    if let Some(v) = t.get("weight") {
        match r.table(v, "[controller.weight]", &["a", "b", "c"]) {
            Some(w) => {
                let a = r.rational_key(&w, "a", "weight a", "≥ 0", nonneg);
                let b = r.rational_key(&w, "b", "weight b", "> 0", positive);
                let cc = r.rational_key(&w, "c", "weight c", "≥ 0", nonneg);
                match (a, b, cc) {
                    (Some(a), Some(b), Some(c2)) => c.weight = WeightLaw { a, b, c: c2 },
                    _ => ok = false,
                }
            }
            None => ok = false,
        }
    }
    ok.then_some(c)
}

/// Reads the whole document. Returns `None` only when the top level is unusable.
pub(crate) fn read(r: &mut Reader<'_>, doc: &DeTable<'_>, doc_span: Range<usize>) -> Draft {
    r.check_keys(doc, "the description", TOP_KEYS);
    let top = Table {
        table: doc,
        span: doc_span,
        what: "the description".into(),
        is_document: true,
    };
    let mut spans = Spans::default();
    let mut robot = Robot {
        name: String::new(),
        dh: DhConvention::Standard,
        gravity: [Rational::ZERO, Rational::ZERO, constant(-981, 100)],
        base: Base::default(),
        joints: Vec::new(),
        platform: Platform {
            dof: 0,
            delay: Vec::new(),
        },
        convention: AngleConvention::Relative,
        task: Task {
            kind: TaskKind::Planar,
            link: 0,
            offset: [Rational::ZERO; 3],
        },
        controller: Controller {
            kp: vec![],
            kd: vec![],
            kn: vec![],
            rate: Rational::ONE,
            obstacles: Obstacles {
                d_soi: Rational::ONE,
                k_s: Rational::ZERO,
            },
            weight: WeightLaw {
                a: Rational::ZERO,
                b: Rational::ONE,
                c: Rational::ZERO,
            },
        },
    };

    if let Some(v) = top.get("name") {
        if let Some(name) = r.string(v, "robot name") {
            if is_identifier(name, true) {
                robot.name = name.to_owned();
            } else {
                r.errors.push(
                    super::diagnostic::Diagnostic::new(v.span(), format!("robot name \"{name}\" is not a lowercase identifier"))
                        .with_help("the name names the generated crate: use [a-z][a-z0-9_]*, e.g. \"xr4000_arm4\""),
                );
            }
        }
    } else {
        r.errors.push(
            super::diagnostic::Diagnostic::file_level("missing key `name` in the description")
                .with_help("add `name = \"my_robot\"` at the top: it names the generated crate"),
        );
    }
    if let Some(v) = top.get("dh")
        && let Some(dh) = r.choice(
            v,
            "DH convention",
            &[
                ("standard", DhConvention::Standard),
                ("modified", DhConvention::Modified),
            ],
        )
    {
        robot.dh = dh;
    }
    if let Some(v) = top.get("gravity")
        && let Some(g) = r.vec3(v, "gravity")
    {
        robot.gravity = g;
    }
    if let Some(v) = top.get("base")
        && let Some(b) = read_base(r, v)
    {
        robot.base = b;
    }

    // The chain.
    let mut joints_ok = Vec::new();
    let mut names_ok = Vec::new();
    match top.get("joint") {
        None => r.errors.push(
            super::diagnostic::Diagnostic::file_level(
                "empty chain: the description has no [[joint]] tables",
            )
            .with_help(
                "list the joints in order, platform joints first, each as a [[joint]] table",
            ),
        ),
        Some(v) => {
            if let Some(items) = r.array(v, "`joint`") {
                if items.is_empty() {
                    r.error(v.span(), "empty chain: `joint` holds no joints");
                }
                for (i, item) in items.iter().enumerate() {
                    let (joint, js, name) = read_joint(r, item, i);
                    joints_ok.push(joint.is_some());
                    names_ok.push(name.is_some());
                    // A stand-in for a joint that failed to read keeps the name that did
                    // read, so that later rules do not report phantom problems.
                    let name = name.unwrap_or_else(|| format!("q{}", i + 1));
                    robot.joints.push(joint.unwrap_or_else(|| Joint {
                        name,
                        kind: JointKind::Revolute,
                        alpha: QuarterTurns::default(),
                        a: Rational::ZERO,
                        theta: QuarterTurns::default(),
                        d: Rational::ZERO,
                        link: Link::default(),
                        limits: Limits::default(),
                        friction: None,
                    }));
                    spans.joints.push(js);
                }
            }
        }
    }
    let n = robot.joints.len();

    let mut dof_ok = false;
    if let Some(v) = top.require(r, "platform")
        && let Some(t) = r.table(v, "[platform]", &["dof", "delay"])
    {
        if let Some(dv) = t.require(r, "dof") {
            spans.dof = Some(dv.span());
            match r.integer(dv, "platform dof") {
                Some(p) if p >= 0 => {
                    robot.platform.dof = p as usize;
                    dof_ok = true;
                }
                Some(p) => r.error(dv.span(), format!("platform dof must be ≥ 0, got {p}")),
                None => {}
            }
        }
        robot.platform.delay = vec![Rational::ZERO; robot.platform.dof];
        if let Some(dv) = t.get("delay")
            && dof_ok
            && let Some(x) = r.gains(
                dv,
                "platform delay",
                robot.platform.dof,
                "one per platform DoF",
                "≥ 0",
                nonneg,
            )
        {
            robot.platform.delay = x;
        }
    }
    if let Some(v) = top.get("arm")
        && let Some(t) = r.table(v, "[arm]", &["convention"])
        && let Some(cv) = t.require(r, "convention")
    {
        spans.convention = Some(cv.span());
        if let Some(c) = r.choice(
            cv,
            "arm convention",
            &[
                ("relative", AngleConvention::Relative),
                ("absolute", AngleConvention::Absolute),
            ],
        ) {
            robot.convention = c;
        }
    }

    let mut task_ok = false;
    if let Some(v) = top.require(r, "task") {
        spans.task_section = Some(v.span());
        if let Some(t) = r.table(v, "[task]", &["kind", "link", "offset"]) {
            spans.task_section = Some(t.header_span(r.source));
            let kind = t.require(r, "kind").and_then(|kv| {
                r.choice(
                    kv,
                    "task kind",
                    &[
                        ("planar", TaskKind::Planar),
                        ("position", TaskKind::Position),
                    ],
                )
            });
            let link = match t.get("link") {
                Some(lv) => {
                    spans.task_link = Some(lv.span());
                    r.string(lv, "task link").and_then(|name| {
                        let found = robot.joints.iter().position(|j| j.name == name);
                        // Only sure it is missing when every joint's name was read.
                        if found.is_none()
                            && !robot.joints.is_empty()
                            && names_ok.iter().all(|&ok| ok)
                        {
                            let names: Vec<&str> =
                                robot.joints.iter().map(|j| j.name.as_str()).collect();
                            let mut d = super::diagnostic::Diagnostic::new(
                                lv.span(),
                                format!(
                                    "the tool is on link \"{name}\", but no joint has that name"
                                ),
                            );
                            d = match super::reader::suggest(name, &names) {
                                Some(s) => d.with_help(format!("did you mean \"{s}\"?")),
                                None => d.with_help(format!("joints: {}", names.join(", "))),
                            };
                            r.errors.push(d);
                        }
                        found
                    })
                }
                None => n.checked_sub(1),
            };
            let offset = match t.get("offset") {
                Some(ov) => r.vec3(ov, "tool offset"),
                None => Some([Rational::ZERO; 3]),
            };
            if let (Some(kind), Some(link), Some(offset)) = (kind, link, offset) {
                robot.task = Task { kind, link, offset };
                task_ok = true;
            }
        }
    }

    if let Some(c) = read_controller(r, top.get("controller"), robot.task.kind.dim(), n) {
        robot.controller = c;
    }

    Draft {
        robot,
        spans,
        dof_ok,
        task_ok,
        joints_ok,
        names_ok,
    }
}
