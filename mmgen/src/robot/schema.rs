//! The description's layout: which tables and keys exist, their types and defaults. Reads the
//! spanned TOML tree into the model, checking each value on its own as it goes; the rules that
//! relate several values live in [`super::validate`].

use core::ops::Range;

use toml::de::{DeTable, DeValue};

use super::assemble::{Entry, NotAChain, assemble};
use super::draft::{Draft, JointSpans, Spans};
use super::joints::{read_joint, read_limits, read_link};
use super::model::*;
use super::reader::{Reader, Table, Value, entries};
use super::urdf::Urdf;
use super::urdf::import::{Imported, Motion, UrdfPlatform, import};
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
    "urdf",
    "limits",
    "model",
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

pub(crate) fn is_identifier(s: &str, lowercase_only: bool) -> bool {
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

impl Reader<'_> {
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

    pub(crate) fn optional_rational(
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

/// `motions = ["x", "y", "yaw"]`: a subset of the platform's motions, in that order.
fn read_motions(r: &mut Reader<'_>, value: &Value<'_>) -> Option<Vec<Motion>> {
    let items = r.array(value, "platform motions")?;
    let mut out: Vec<Motion> = Vec::new();
    let mut ok = true;
    for item in items {
        let Some(m) = r.choice(item, "platform motion", &Motion::ALL.map(|m| (m.name(), m))) else {
            ok = false;
            continue;
        };
        let order = |m: Motion| m as u8;
        if out.last().is_some_and(|&last| order(last) >= order(m)) {
            r.errors.push(
                super::diagnostic::Diagnostic::new(item.span(), format!("platform motion \"{}\" is repeated or out of order", m.name()))
                    .with_help("list each motion once, in the order x, y, yaw: these are the first joint coordinates"),
            );
            ok = false;
        }
        out.push(m);
    }
    ok.then_some(out)
}

/// The `[urdf]` table: reads the URDF file (relative to the description), finds the chain
/// root → tip and imports it onto `platform`. Problems inside the URDF become the reader's
/// external diagnostics, located in the URDF.
fn read_urdf(r: &mut Reader<'_>, value: &Value<'_>, platform: &UrdfPlatform) -> Option<Imported> {
    let t = r.table(value, "[urdf]", &["file", "tip", "root"])?;
    let fv = t.require(r, "file");
    let file = fv.and_then(|v| r.string(v, "URDF file").map(|s| (s.to_owned(), v.span())));
    let tv = t.require(r, "tip");
    let tip = tv.and_then(|v| r.string(v, "tip link").map(|s| (s.to_owned(), v.span())));
    let root = match t.get("root") {
        Some(v) => Some(r.string(v, "root link").map(|s| (s.to_owned(), v.span()))?),
        None => None,
    };
    let ((file, file_span), (tip, tip_span)) = (file?, tip?);
    let path = r.dir.join(&file);
    let source = match std::fs::read_to_string(&path) {
        Ok(s) => s,
        Err(e) => {
            r.error(file_span, format!("cannot read {}: {e}", path.display()));
            return None;
        }
    };
    let urdf = match Urdf::parse(&path.display().to_string(), &source) {
        Ok(u) => u,
        Err(d) => {
            r.external = Some(d);
            return None;
        }
    };
    let chain = match urdf.chain_located(root.as_ref().map(|(s, _)| s.as_str()), &tip) {
        Ok(c) => c,
        Err(d) => {
            // A missing or misplaced link is the description's mistake: point at its name.
            let span = match (&root, d.message.contains("root link")) {
                (Some((_, span)), true) => span.clone(),
                _ => tip_span,
            };
            let mut located = super::diagnostic::Diagnostic::new(span, d.message);
            if let Some(help) = d.help {
                located = located.with_help(help);
            }
            r.errors.push(located);
            return None;
        }
    };
    match import(&urdf, &chain, platform, &mut r.angles) {
        Ok(imported) => {
            r.sources.push(path);
            Some(imported)
        }
        Err(d) => {
            r.external = Some(urdf.diagnostics(vec![d]));
            None
        }
    }
}

fn read_base(r: &mut Reader<'_>, value: &Value<'_>) -> Option<Frame> {
    let t = r.table(value, "[base]", &["rotation", "translation"])?;
    let mut base = Frame::identity();
    let mut ok = true;
    if let Some(v) = t.get("rotation") {
        let rows = r.list(v, "base rotation", 3, |r, row, w| r.vec3(row, w));
        match rows {
            Some(rows) => {
                let Ok::<[[Rational; 3]; 3], _>(rotation) = rows.try_into() else {
                    return None;
                };
                ok &= validate::rotation(r, &rotation, v.span());
                base.rotation = crate::sym::matrix::constant_mat(&rotation);
            }
            None => ok = false,
        }
    }
    if let Some(v) = t.get("translation") {
        match r.vec3(v, "base translation") {
            Some(x) => base.translation = crate::sym::matrix::constant_vec(&x),
            None => ok = false,
        }
    }
    ok.then_some(base)
}

/// The `[controller]` table of a robot with `task_dim` task dimensions and `n` joints; `n` is
/// `None` when the chain could not be read (its URDF is invalid, and reported), so that a gain
/// per joint is checked entry by entry but not counted against a chain that is not there.
fn read_controller(
    r: &mut Reader<'_>,
    value: Option<&Value<'_>>,
    task_dim: usize,
    n: Option<usize>,
    m: Option<usize>,
    differential: bool,
) -> Option<Controller> {
    // The thesis's values (chapter 5) where the description gives none.
    let thesis = Rational::integer;
    let mut c = Controller {
        kp: vec![thesis(1000); task_dim],
        kd: vec![thesis(160); task_dim],
        kn: vec![Rational::ONE; n.unwrap_or(0)],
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
        posture_gain: Rational::ONE,
        heading_gain: Rational::ONE,
        look_ahead: Rational::integer(2),
        rest: None,
    };
    let Some(value) = value else { return Some(c) };
    let t = r.table(
        value,
        "[controller]",
        &[
            "kp",
            "kd",
            "kn",
            "rate",
            "obstacles",
            "weight",
            "rest",
            "posture_gain",
            "heading_gain",
            "look_ahead",
        ],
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
        let listed = match v.get_ref() {
            DeValue::Array(items) => Some(items.len()),
            _ => None,
        };
        let n = n.or(listed).unwrap_or(0);
        set(
            &mut c.kn,
            r.gains(v, "kn", n, "one per joint", "≥ 0", nonneg),
        );
    }
    if let Some(v) = t.get("posture_gain") {
        match r.rational_where(v, "posture gain", "≥ 0", nonneg) {
            Some(x) => c.posture_gain = x,
            None => ok = false,
        }
    }
    if !differential {
        refuse_keys(
            r,
            &t,
            &["heading_gain", "look_ahead"],
            "is the heading law's, which only a differential drive has",
            "give [platform] kind = \"differential\", or leave it out",
        );
    }
    if let Some(v) = t.get("heading_gain") {
        match r.rational_where(v, "heading gain", "≥ 0", nonneg) {
            Some(x) => c.heading_gain = x,
            None => ok = false,
        }
    }
    if let Some(v) = t.get("look_ahead") {
        match r.rational_where(v, "look-ahead time", "≥ 0", nonneg) {
            Some(x) => c.look_ahead = x,
            None => ok = false,
        }
    }
    if let (Some(v), Some(m)) = (t.get("rest"), m) {
        match r.gains(
            v,
            "rest",
            m,
            "one per arm joint, rad or m",
            "a number",
            |_| true,
        ) {
            Some(x) => c.rest = Some(x),
            None => ok = false,
        }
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
        base: Frame::identity(),
        joints: Vec::new(),
        platform: Platform {
            dof: 0,
            delay: Vec::new(),
            drive: None,
        },
        convention: AngleConvention::Relative,
        task: Task {
            kind: TaskKind::Planar,
            link: 0,
            offset: Default::default(),
            rotation: Frame::identity().rotation,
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
            posture_gain: Rational::ZERO,
            heading_gain: Rational::ZERO,
            look_ahead: Rational::ZERO,
            rest: None,
        },
        parameters: ParameterForm::Specialised,
        constant_angles: Vec::new(),
        roundings: Vec::new(),
        files: Vec::new(),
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
    if let Some(v) = top.get("model")
        && let Some(t) = r.table(v, "[model]", &["parameters"])
        && let Some(form) = t.get("parameters")
        && let Some(form) = r.choice(
            form,
            "parameter form",
            &[
                ("specialised", ParameterForm::Specialised),
                ("runtime", ParameterForm::Runtime),
            ],
        )
    {
        robot.parameters = form;
    }
    if let Some(v) = top.get("gravity")
        && let Some(g) = r.vec3(v, "gravity")
    {
        robot.gravity = g;
    }
    if let Some(v) = top.get("base") {
        if top.get("urdf").is_some() {
            r.errors.push(
                super::diagnostic::Diagnostic::new(
                    v.span(),
                    "with [urdf], the root link is placed by the platform's `mount`",
                )
                .with_help(
                    "move the frame into [platform] as mount = { xyz = [...], rpy = [...] }",
                ),
            );
        } else if let Some(b) = read_base(r, v) {
            robot.base = b;
        }
    }

    // The chain: `[[joint]]` tables, or a URDF's chain (read after `[platform]`, which places it).
    let urdf_value = top.get("urdf");
    let mut entries: Vec<Option<Entry>> = Vec::new();
    let mut entry_spans: Vec<JointSpans> = Vec::new();
    let mut entry_names_ok: Vec<bool> = Vec::new();
    let mut names: Vec<String> = Vec::new();
    match (top.get("joint"), urdf_value) {
        (Some(v), Some(_)) => r.errors.push(
            super::diagnostic::Diagnostic::new(v.span(), "a description takes its chain from `[urdf]` or from [[joint]] tables, not both")
                .with_help("remove the [[joint]] tables, or the [urdf] table"),
        ),
        (None, Some(_)) => {}
        (None, None) => r.errors.push(
            super::diagnostic::Diagnostic::file_level(
                "empty chain: the description has no [[joint]] tables",
            )
            .with_help(
                "list the joints in order, platform joints first, each as a [[joint]] table, or take them from a URDF with an [urdf] table",
            ),
        ),
        (Some(v), None) => {
            if let Some(items) = r.array(v, "`joint`") {
                if items.is_empty() {
                    r.error(v.span(), "empty chain: `joint` holds no joints");
                }
                for (i, item) in items.iter().enumerate() {
                    let (entry, js, name) = read_joint(r, item, i, &names);
                    entry_names_ok.push(name.is_some());
                    // A stand-in for a joint that failed to read keeps the name that did
                    // read, so that later rules do not report phantom problems.
                    names.push(name.unwrap_or_else(|| format!("q{}", i + 1)));
                    entries.push(entry);
                    entry_spans.push(js);
                }
            }
        }
    }

    let mut dof_ok = false;
    let mut differential = false;
    let mut urdf_platform = None;
    let mut urdf_chain: Option<Imported> = None;
    if let Some(v) = top.require(r, "platform")
        && let Some(t) = r.table(
            v,
            "[platform]",
            &[
                "dof",
                "delay",
                "motions",
                "mount",
                "body",
                "kind",
                "axle",
                "wheel_radius",
                "track",
                "velocity",
                "acceleration",
            ],
        )
    {
        differential = read_platform_kind(r, &t);
        if !differential {
            refuse_keys(
                r,
                &t,
                &["axle", "wheel_radius", "track", "velocity", "acceleration"],
                "is a differential drive's",
                "give [platform] kind = \"differential\"; a holonomic platform's limits are its joints' ([limits] x = { velocity = … })",
            );
        }
        if urdf_value.is_none() {
            for key in ["motions", "mount", "body"] {
                if let Some(kv) = t.get(key) {
                    r.errors.push(
                        super::diagnostic::Diagnostic::new(kv.span(), format!("`{key}` places the root link of a URDF chain"))
                            .with_help("with [[joint]] tables the platform is the first `dof` joints; give its bodies as their links"),
                    );
                }
            }
        }
        let motions = match (t.get("motions"), urdf_value) {
            (Some(mv), Some(_)) => {
                spans.dof = Some(mv.span());
                read_motions(r, mv)
            }
            _ => None,
        };
        match (motions, t.get("dof")) {
            (Some(m), Some(dv)) => {
                r.error(
                    dv.span(),
                    "give the platform `dof` or its `motions`, not both",
                );
                robot.platform.dof = m.len();
            }
            (Some(m), None) => {
                robot.platform.dof = m.len();
                dof_ok = true;
                urdf_platform = Some(m);
            }
            (None, dv) => {
                let dv = match dv {
                    Some(dv) => Some(dv),
                    None if t.get("motions").is_some() => None,
                    None => t.require(r, "dof"),
                };
                if let Some(dv) = dv {
                    spans.dof = Some(dv.span());
                    match r.integer(dv, "platform dof") {
                        Some(p) if p >= 0 && (urdf_value.is_none() || p <= 3) => {
                            robot.platform.dof = p as usize;
                            dof_ok = true;
                            let all = Motion::ALL;
                            urdf_platform = all.get(..p as usize).map(<[Motion]>::to_vec);
                        }
                        Some(p) if p >= 0 => r.errors.push(
                            super::diagnostic::Diagnostic::new(dv.span(), format!("a URDF's root link moves by at most 3 platform motions (x, y, yaw), got dof = {p}"))
                                .with_help("dof = 3 is x, y and yaw; pick fewer with motions = [\"x\"]"),
                        ),
                        Some(p) => r.error(dv.span(), format!("platform dof must be ≥ 0, got {p}")),
                        None => {}
                    }
                }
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
        if differential {
            robot.platform.drive =
                read_drive(r, &t, urdf_value.is_some(), urdf_platform.as_deref());
        }
        if let (Some(uv), Some(motions)) = (urdf_value, urdf_platform.take()) {
            let mount = match t.get("mount") {
                Some(mv) => r.origin(mv, "the platform mount"),
                None => Some(Frame::identity()),
            };
            let body = match t.get("body") {
                Some(bv) => r
                    .table(
                        bv,
                        "the platform body",
                        &["mass", "com", "inertia", "inertia_rpy"],
                    )
                    .and_then(|bt| read_link(r, &bt, "the platform body"))
                    .map(Some),
                None => Some(None),
            };
            if let (Some(mount), Some(body)) = (mount, body) {
                let platform = UrdfPlatform {
                    motions,
                    mount,
                    body,
                };
                urdf_chain = read_urdf(r, uv, &platform);
            }
        }
    }
    if let Some(imported) = &urdf_chain {
        let span = urdf_value.map_or(0..0, |v| v.span());
        for e in &imported.entries {
            names.push(e.name.clone());
            entries.push(Some(e.clone()));
            entry_names_ok.push(true);
            entry_spans.push(JointSpans {
                table: span.clone(),
                ..Default::default()
            });
        }
        robot.convention = AngleConvention::Relative;
    }

    // Fold the fixed joints away.
    let mut placement: Option<Vec<(Option<usize>, Frame)>> = None;
    let mut joints_ok = Vec::new();
    let mut names_ok = Vec::new();
    if !entries.is_empty() && entries.iter().all(Option::is_some) {
        let all: Vec<Entry> = entries.iter().flatten().cloned().collect();
        match assemble(&all, &robot.base, robot.dh) {
            Ok(chain) => {
                robot.base = chain.base;
                robot.joints = chain.joints;
                for &e in &chain.entry_of {
                    spans.joints.push(entry_spans[e].clone());
                    joints_ok.push(true);
                    names_ok.push(true);
                }
                placement = Some(chain.placement);
            }
            Err(NotAChain { entry, expected }) => {
                let what = &all[entry].name;
                let after = expected.map_or("the world".to_owned(), |n| format!("joint `{n}`"));
                r.errors.push(
                    super::diagnostic::Diagnostic::new(
                        entry_spans[entry].table.clone(),
                        format!("joint `{what}` does not continue the chain from {after}"),
                    )
                    .with_help("each movable joint must hang, through fixed joints only, from the movable joint before it: mmgen models one chain"),
                );
            }
        }
    }
    if placement.is_none() {
        // Stand-ins, so that the remaining rules can still run on what did read.
        for (i, entry) in entries.iter().enumerate() {
            if entry.as_ref().is_some_and(|e| e.kind.is_none()) {
                continue;
            }
            robot.joints.push(Joint {
                name: names[i].clone(),
                kind: entry
                    .as_ref()
                    .and_then(|e| e.kind)
                    .unwrap_or(JointKind::Revolute),
                geometry: entry
                    .as_ref()
                    .map_or(Geometry::Dh(Dh::default()), |e| e.geometry.clone()),
                link: entry.as_ref().map(|e| e.body.clone()).unwrap_or_default(),
                limits: Limits::default(),
                friction: None,
            });
            spans.joints.push(entry_spans[i].clone());
            joints_ok.push(entry.is_some());
            names_ok.push(entry_names_ok[i]);
        }
    }
    let n = robot.joints.len();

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
            if urdf_value.is_some() && c == AngleConvention::Absolute {
                r.errors.push(
                    super::diagnostic::Diagnostic::new(
                        cv.span(),
                        "a URDF's joint angles are relative",
                    )
                    .with_help(
                        "absolute arm angles (thesis 2.5.1) need a DH table of parallel axes",
                    ),
                );
            } else {
                robot.convention = c;
            }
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
                        TaskKind::Planar,
                        TaskKind::Position,
                        TaskKind::PlanarPose,
                        TaskKind::Pose,
                    ]
                    .map(|k| (k.name(), k)),
                )
            });
            // The entry carrying the tool: named by `link`, the URDF's tip, or the last one.
            let entry = match (t.get("link"), &urdf_chain) {
                (Some(lv), Some(_)) => {
                    r.errors.push(
                        super::diagnostic::Diagnostic::new(
                            lv.span(),
                            "with [urdf], the tool is on the `tip` link",
                        )
                        .with_help("remove `link` from [task]; name the link in [urdf] as `tip`"),
                    );
                    None
                }
                (None, Some(imported)) => Some(imported.tip),
                (Some(lv), None) => {
                    spans.task_link = Some(lv.span());
                    r.string(lv, "task link").and_then(|name| {
                        let found = names.iter().position(|j| j == name);
                        // Only sure it is missing when every joint's name was read.
                        if found.is_none()
                            && !names.is_empty()
                            && entry_names_ok.iter().all(|&ok| ok)
                        {
                            let all: Vec<&str> = names.iter().map(String::as_str).collect();
                            let mut d = super::diagnostic::Diagnostic::new(
                                lv.span(),
                                format!(
                                    "the tool is on link \"{name}\", but no joint has that name"
                                ),
                            );
                            d = match super::reader::suggest(name, &all) {
                                Some(s) => d.with_help(format!("did you mean \"{s}\"?")),
                                None => d.with_help(format!("joints: {}", all.join(", "))),
                            };
                            r.errors.push(d);
                        }
                        found
                    })
                }
                (None, None) => names.len().checked_sub(1),
            };
            let offset = match t.get("offset") {
                Some(ov) => r.vec3(ov, "tool offset"),
                None => Some([Rational::ZERO, Rational::ZERO, Rational::ZERO]),
            };
            if let (Some(kind), Some(entry), Some(offset)) = (kind, entry, offset) {
                let offset = crate::sym::matrix::constant_vec(&offset);
                let placed = match &placement {
                    Some(placement) => match &placement[entry] {
                        (Some(link), frame) => {
                            Some((*link, frame.point(&offset), frame.rotation.clone()))
                        }
                        (None, _) => {
                            r.errors.push(
                                super::diagnostic::Diagnostic::new(
                                    spans
                                        .task_link
                                        .clone()
                                        .or(spans.task_section.clone())
                                        .unwrap_or(0..0),
                                    format!(
                                        "the tool is on `{}`, which is fixed to the world",
                                        names[entry]
                                    ),
                                )
                                .with_help("the task point must ride on a moving link"),
                            );
                            None
                        }
                    },
                    // Stand-in joints: the movable entries only, in order.
                    None => robot
                        .joints
                        .iter()
                        .position(|j| j.name == names[entry])
                        .map(|link| (link, offset, Frame::identity().rotation)),
                };
                if let Some((link, offset, rotation)) = placed {
                    robot.task = Task {
                        kind,
                        link,
                        offset,
                        rotation,
                    };
                    task_ok = true;
                }
            }
        }
    }
    // A URDF that did not read has left no chain: its joints are not known to be none.
    let chain_known = urdf_value.is_none() || urdf_chain.is_some();
    if let Some(v) = top.get("limits")
        && chain_known
    {
        let locked = if differential { robot.platform.dof } else { 0 };
        read_limit_overrides(r, v, &mut robot.joints, locked);
    }
    if let Some(c) = read_controller(
        r,
        top.get("controller"),
        robot.task.kind.dim(),
        chain_known.then_some(n),
        chain_known.then_some(n.saturating_sub(robot.platform.dof)),
        differential,
    ) {
        // A rest posture outside the joint limits would drive the arm into them.
        let rest_span = top
            .get("controller")
            .and_then(|v| v.get_ref().as_table())
            .and_then(|t| t.get("rest"))
            .map(|v| v.span());
        if let (Some(rest), Some(span)) = (&c.rest, rest_span) {
            let p = robot.platform.dof;
            for (joint, x) in robot.joints.iter().skip(p).zip(rest) {
                let x = x.to_f64();
                let (lo, hi) = (
                    joint
                        .limits
                        .lower
                        .as_ref()
                        .map_or(f64::NEG_INFINITY, |l| l.to_f64()),
                    joint
                        .limits
                        .upper
                        .as_ref()
                        .map_or(f64::INFINITY, |u| u.to_f64()),
                );
                if x < lo || x > hi {
                    r.errors.push(
                        super::diagnostic::Diagnostic::new(
                            span.clone(),
                            format!(
                                "the rest posture of joint `{}` ({x}) is outside its limits [{lo}, {hi}]",
                                joint.name
                            ),
                        )
                        .with_help("the posture law would drive the arm into its limits: choose a rest inside them"),
                    );
                }
            }
        }
        robot.controller = c;
    }
    robot.constant_angles = r.angles.table.clone();
    robot.roundings = r.angles.roundings.clone();

    Draft {
        robot,
        spans,
        dof_ok,
        task_ok,
        joints_ok,
        names_ok,
    }
}

/// `[limits]`: per joint, by name, limits that replace or add to the joint's own (a URDF has
/// no acceleration limits and its platform joints none at all), e.g.
/// `[limits] x = { velocity = 1.1, acceleration = 1 }`.
/// The first `locked` joints (a differential drive's x, y, yaw) take none.
fn read_limit_overrides(
    r: &mut Reader<'_>,
    value: &Value<'_>,
    joints: &mut [Joint],
    locked: usize,
) {
    let names: Vec<String> = joints.iter().map(|j| j.name.clone()).collect();
    let keys: Vec<&str> = names.iter().map(String::as_str).collect();
    let Some(t) = r.table(value, "[limits] (joint names)", &keys) else {
        return;
    };
    for (i, joint) in joints.iter_mut().enumerate() {
        let Some(v) = t.get(&joint.name) else {
            continue;
        };
        if i < locked {
            r.errors.push(
                super::diagnostic::Diagnostic::new(
                    v.span(),
                    format!("a differential platform's `{}` takes no limits of its own", joint.name),
                )
                .with_help("its limits are on v and ω: [platform] velocity = [v, ω] and acceleration = [v̇, ω̇]"),
            );
            continue;
        }
        let what = format!("joint `{}`", joint.name);
        let Some(extra) = read_limits(r, v, &what) else {
            continue;
        };
        let l = &mut joint.limits;
        for (slot, new) in [
            (&mut l.lower, extra.lower),
            (&mut l.upper, extra.upper),
            (&mut l.velocity, extra.velocity),
            (&mut l.acceleration, extra.acceleration),
            (&mut l.torque, extra.torque),
        ] {
            if new.is_some() {
                *slot = new;
            }
        }
        if let (Some(lo), Some(hi)) = (&l.lower, &l.upper)
            && lo.to_f64() > hi.to_f64()
        {
            r.error(
                v.span(),
                format!(
                    "with these limits joint `{}` has lower ({}) > upper ({})",
                    joint.name,
                    lo.to_f64(),
                    hi.to_f64()
                ),
            );
        }
    }
}

/// An error at each of `keys` that `t` holds: "`key` {what}", with `help`.
fn refuse_keys(r: &mut Reader<'_>, t: &Table<'_, '_>, keys: &[&str], what: &str, help: &str) {
    for key in keys {
        if let Some(kv) = t.get(key) {
            r.errors.push(
                super::diagnostic::Diagnostic::new(kv.span(), format!("`{key}` {what}"))
                    .with_help(help),
            );
        }
    }
}

/// `[platform] kind`: `"holonomic"` (the default) or `"differential"`; true for the latter.
fn read_platform_kind(r: &mut Reader<'_>, t: &Table<'_, '_>) -> bool {
    let Some(v) = t.get("kind") else {
        return false;
    };
    r.choice(
        v,
        "platform kind",
        &[("holonomic", false), ("differential", true)],
    )
    .unwrap_or(false)
}

/// A differential drive's keys of `[platform]`: it needs a URDF chain on all three platform
/// motions (x, y, yaw), `wheel_radius` and `track`; `axle`, `velocity` and `acceleration` are
/// optional.
fn read_drive(
    r: &mut Reader<'_>,
    t: &Table<'_, '_>,
    urdf: bool,
    motions: Option<&[Motion]>,
) -> Option<Drive> {
    let kind_span = t.get("kind").map_or(0..0, |v| v.span());
    if !urdf {
        r.errors.push(
            super::diagnostic::Diagnostic::new(
                kind_span,
                "a differential platform takes its chain from a URDF ([urdf])",
            )
            .with_help("mmgen then knows its coordinates are world x, y and the yaw; with [[joint]] tables use kind = \"holonomic\""),
        );
        return None;
    }
    if motions.is_some_and(|m| m != Motion::ALL) {
        r.errors.push(
            super::diagnostic::Diagnostic::new(
                kind_span,
                "a differential platform moves in all three of x, y and yaw",
            )
            .with_help("give it dof = 3 (or motions = [\"x\", \"y\", \"yaw\"])"),
        );
        return None;
    }
    let axle = match t.get("axle") {
        Some(v) => r.rational(v, "the axle offset"),
        None => Some(Rational::ZERO),
    };
    let wheel_radius = t
        .require(r, "wheel_radius")
        .and_then(|v| r.rational_where(v, "the wheel radius", "> 0", positive));
    let track = t
        .require(r, "track")
        .and_then(|v| r.rational_where(v, "the track", "> 0", positive));
    let mut pair = |key: &str, what: &str| -> Option<[Option<Rational>; 2]> {
        match t.get(key) {
            None => Some([None, None]),
            Some(v) => r
                .list(v, what, 2, |r, v, w| {
                    r.rational_where(v, w, "> 0", positive)
                })
                .map(|l| [Some(l[0].clone()), Some(l[1].clone())]),
        }
    };
    let velocity = pair("velocity", "the platform's velocity limits [v, ω]");
    let acceleration = pair("acceleration", "the platform's acceleration limits [v̇, ω̇]");
    Some(Drive {
        axle: axle?,
        wheel_radius: wheel_radius?,
        track: track?,
        velocity: velocity?,
        acceleration: acceleration?,
    })
}
