// The random states both sides of the user-crate check print their torques at (included by
// the user crate's main.rs and by mmgen-tests' `xr4000_torques` example, so the two draw the
// same states).

/// A linear congruential generator: uniform numbers in [lo, hi).
struct Lcg(u64);

impl Lcg {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }

    fn array<const K: usize>(&mut self, lo: f64, hi: f64) -> [f64; K] {
        core::array::from_fn(|_| self.uniform(lo, hi))
    }
}

/// One line per state: the bits of `arm_torque(q, q̇, q̈)` and of the arm torques of one
/// combined-controller step towards a reference near the tip.
macro_rules! print_torques {
    ($robot:ident) => {{
        let mut rng = Lcg(0x5eed);
        for _ in 0..200 {
            let q: [f64; $robot::N] = rng.array(-3.0, 3.0);
            let qd: [f64; $robot::N] = rng.array(-2.0, 2.0);
            let qdd: [f64; $robot::N] = rng.array(-5.0, 5.0);
            let torque = $robot::arm_torque(&q, &qd, &qdd);
            let x = $robot::forward_kinematics(&q);
            let reference = $robot::Reference { r: core::array::from_fn(|i| x[i] + 0.01), rd: [0.0; $robot::TASK], rdd: [0.0; $robot::TASK] };
            let command = $robot::Combined::new($robot::CONFIG, [0.0; $robot::P]).step(&q, &qd, &reference, None, 0.002);
            let bits: Vec<String> = torque.iter().chain(&command.arm_torque).map(|t| format!("{:016x}", t.to_bits())).collect();
            println!("{}", bits.join(" "));
        }
    }};
}
