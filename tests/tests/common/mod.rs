//! Test-only helpers shared by several integration tests.

#![allow(dead_code)]

pub mod rnea;
pub mod urdf_model;
pub mod urdf_robots;

use std::path::{Path, PathBuf};

use mmgen::Robot;

/// Every description under `robots/` and `tests/descriptions/valid/`, by file stem.
pub fn robots() -> Vec<(String, Robot)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files: Vec<PathBuf> = Vec::new();
    for dir in [root.join("../robots"), root.join("descriptions/valid")] {
        files.extend(
            std::fs::read_dir(dir)
                .unwrap()
                .map(|e| e.unwrap().path())
                .filter(|p| p.extension().is_some_and(|e| e == "toml")),
        );
    }
    files.sort();
    files
        .into_iter()
        .map(|p| {
            (
                p.file_stem().unwrap().to_string_lossy().into_owned(),
                mmgen::Robot::from_path(&p).unwrap(),
            )
        })
        .collect()
}

/// The robots whose every joint is a DH row: what the DH Newton–Euler baseline of [`rnea`]
/// takes. The URDF robots are checked against [`urdf_model`]'s instead.
pub fn dh_robots() -> Vec<(String, Robot)> {
    robots()
        .into_iter()
        .filter(|(_, r)| r.joints.iter().all(|j| j.dh().is_some()))
        .collect()
}

/// One robot by file stem.
pub fn robot(name: &str) -> Robot {
    robots()
        .into_iter()
        .find(|(n, _)| n == name)
        .unwrap_or_else(|| panic!("no robot {name}"))
        .1
}

/// A small deterministic generator (xorshift64*), so failures reproduce.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed.max(1))
    }

    pub fn next_f64(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d);
        (x >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }

    pub fn vector(&mut self, n: usize, lo: f64, hi: f64) -> Vec<f64> {
        (0..n).map(|_| self.uniform(lo, hi)).collect()
    }
}

/// Entrywise `|a_i − b_i| ≤ rel · max(|a_i|, |b_i|, floor)`, with `floor` 10⁻³ of the largest
/// entry: entries that are zero up to rounding compare sensibly (the recursion's rounding
/// scales with its largest intermediate values), yet a 180 kg platform mass no longer sets the
/// tolerance of a 10⁻³ kg·m² arm inertia.
pub fn assert_close(a: &[f64], b: &[f64], rel: f64, what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    let largest = b.iter().chain(a).fold(0.0f64, |m, x| m.max(x.abs()));
    let floor = (1e-3 * largest).max(1e-9);
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        let scale = x.abs().max(y.abs()).max(floor);
        assert!(
            (x - y).abs() <= rel * scale,
            "{what}[{i}]: {x} vs {y} (scale {scale})"
        );
    }
}

/// Entrywise `|a_i − b_i| ≤ rel · max(|a_i|, |b_i|, floor)` with an explicit physical floor.
pub fn assert_close_floor(a: &[f64], b: &[f64], rel: f64, floor: f64, what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        let scale = x.abs().max(y.abs()).max(floor);
        assert!(
            (x - y).abs() <= rel * scale,
            "{what}[{i}]: {x} vs {y} (scale {scale})"
        );
    }
}

/// The robot's total mass, kg: the scale of the recursion's intermediate forces.
pub fn total_mass(robot: &Robot) -> f64 {
    robot.joints.iter().map(|j| j.link.mass.to_f64()).sum()
}

// Finite differences, for checks of derivatives against the functions they differentiate.

/// `q + s · dir`.
pub fn shifted(q: &[f64], dir: &[f64], s: f64) -> Vec<f64> {
    q.iter().zip(dir).map(|(a, b)| a + s * b).collect()
}

/// The k-th unit vector of length n.
pub fn unit(n: usize, k: usize) -> Vec<f64> {
    let mut e = vec![0.0; n];
    e[k] = 1.0;
    e
}

/// `Σ c_i v_i`.
pub fn lin(terms: &[(f64, &[f64])]) -> Vec<f64> {
    let mut r = vec![0.0; terms[0].1.len()];
    for (c, v) in terms {
        for (x, y) in r.iter_mut().zip(v.iter()) {
            *x += c * y;
        }
    }
    r
}

/// f′(0) by the fourth-order central difference (f(−2h) − 8f(−h) + 8f(h) − f(2h)) / 12h:
/// truncation h⁴ f⁽⁵⁾/30, rounding ≈ 1.5·ε·|f| / h (ε = 2.2·10⁻¹⁶).
pub fn d1(f: impl Fn(f64) -> Vec<f64>, h: f64) -> Vec<f64> {
    let (m2, m1, p1, p2) = (f(-2.0 * h), f(-h), f(h), f(2.0 * h));
    lin(&[(1.0, &m2), (-8.0, &m1), (8.0, &p1), (-1.0, &p2)])
        .into_iter()
        .map(|x| x / (12.0 * h))
        .collect()
}

/// f″(0) by the fourth-order central difference
/// (−f(−2h) + 16f(−h) − 30f(0) + 16f(h) − f(2h)) / 12h²: truncation h⁴ f⁽⁶⁾/90, rounding
/// ≈ 5.3·ε·|f| / h².
pub fn d2(f: impl Fn(f64) -> Vec<f64>, h: f64) -> Vec<f64> {
    let (m2, m1, z, p1, p2) = (f(-2.0 * h), f(-h), f(0.0), f(h), f(2.0 * h));
    lin(&[
        (-1.0, &m2),
        (16.0, &m1),
        (-30.0, &z),
        (16.0, &p1),
        (-1.0, &p2),
    ])
    .into_iter()
    .map(|x| x / (12.0 * h * h))
    .collect()
}

// Rotations, for checks of orientation tasks (nalgebra's logarithm, independent of mmgen's).

/// A 3 × 3 matrix, row-major.
pub type M3 = [[f64; 3]; 3];

/// `a · b`.
pub fn mat3_mul(a: &M3, b: &M3) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum()))
}

/// `aᵀ`.
pub fn mat3_transpose(a: &M3) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|j| a[j][i]))
}

/// The rotation vector θu of a rotation matrix, by nalgebra.
pub fn rotation_log(r: &M3) -> [f64; 3] {
    let m = nalgebra::Matrix3::from_fn(|i, j| r[i][j]);
    let v = nalgebra::Rotation3::from_matrix_unchecked(m).scaled_axis();
    [v[0], v[1], v[2]]
}
