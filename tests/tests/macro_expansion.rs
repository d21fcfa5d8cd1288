//! `mobile_manipulator!` in a user crate: the expansion is the CLI's emitted crate, as code and
//! as numbers.

mmgen_runtime::mobile_manipulator!(path = "../robots/xr4000_arm4.toml", mod = xr4000);

mmgen_runtime::mobile_manipulator!(
    toml = r#"
        name = "two_link"
        [platform]
        dof = 1
        [arm]
        convention = "relative"
        [task]
        kind = "planar"
        [[joint]]
        type = "prismatic"
        alpha = "-pi/2"
        a = 0
        theta = "pi/2"
        d = 0
        mass = 5
        com = [0, 0, 0]
        inertia = { xx = 0.1, yy = 0.1, zz = 0.1 }
        [[joint]]
        type = "revolute"
        alpha = 0
        a = 0.5
        theta = 0
        d = 0
        mass = 1
        com = [-0.25, 0, 0]
        inertia = { xx = 0.001, yy = 0.02, zz = 0.02 }
    "#,
    mod = two_link
);

mod common;

use std::path::Path;

#[test]
fn expansion_modules_are_the_emitted_crates_files() {
    let path = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../robots/xr4000_arm4.toml"
    ));
    let robot = mmgen::Robot::from_path(path).unwrap();
    let tokens =
        mmgen::codegen::macro_expansion(&robot, "robots/xr4000_arm4.toml", None, None).unwrap();
    let file: syn::File = syn::parse2(tokens).unwrap();
    // Without `mod = …` the items sit in a private `__mmgen_<name>` module, re-exported by name.
    let wrapper = file
        .items
        .into_iter()
        .find_map(|item| match item {
            syn::Item::Mod(m) if m.ident == "__mmgen_xr4000_arm4" => {
                m.content.map(|(_, items)| items)
            }
            _ => None,
        })
        .expect("the private wrapper module");
    let generated = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../generated/xr4000_arm4/src"
    ));
    let mut compared = 0;
    for item in wrapper {
        let syn::Item::Mod(module) = item else {
            continue;
        };
        let name = module.ident.to_string();
        let (_, items) = module.content.unwrap();
        // The module's inner attributes and items, as a file of their own.
        let inner = module.attrs;
        let as_file: syn::File = syn::parse2(quote::quote!(#(#inner)* #(#items)*)).unwrap();
        let text = prettyplease::unparse(&as_file);
        let committed = std::fs::read_to_string(generated.join(format!("{name}.rs")))
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let committed = committed.split_once('\n').unwrap().1; // the @generated header
        assert_eq!(text, committed, "module {name}");
        compared += 1;
    }
    assert_eq!(
        compared, 6,
        "controller, full, identification, kinematics, model, state"
    );
    // And nothing else: the emitted crate has exactly these modules beside its root.
    let mut files: Vec<String> = std::fs::read_dir(generated)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    files.sort();
    assert_eq!(
        files,
        [
            "controller.rs",
            "full.rs",
            "identification.rs",
            "kinematics.rs",
            "lib.rs",
            "model.rs",
            "state.rs"
        ]
    );
}

#[test]
fn expansion_gives_the_generated_crates_numbers() {
    use xr4000_arm4 as g;
    assert_eq!(
        (xr4000::N, xr4000::P, xr4000::M, xr4000::TASK),
        (g::N, g::P, g::M, g::TASK)
    );
    let mut rng = common::Rng::new(77);
    let array = |v: Vec<f64>| -> [f64; 7] { v.try_into().unwrap() };
    for _ in 0..1000 {
        let (q, qd, qdd) = (
            array(rng.vector(7, -3.0, 3.0)),
            array(rng.vector(7, -2.0, 2.0)),
            array(rng.vector(7, -5.0, 5.0)),
        );
        // Both use the runtime's sine shim and identical straight-line code: bit-for-bit equal
        // (whichever shim the build's features select, both get the same one).
        assert_eq!(
            xr4000::arm_torque(&q, &qd, &qdd),
            g::arm_torque(&q, &qd, &qdd)
        );
        assert_eq!(xr4000::mass_matrix(&q), g::mass_matrix(&q));
        assert_eq!(xr4000::jacobian(&q), g::jacobian(&q));
        assert_eq!(
            xr4000::jacobian_dot_qd(&q, &qd),
            g::jacobian_dot_qd(&q, &qd)
        );
        assert_eq!(xr4000::coriolis_qd(&q, &qd), g::coriolis_qd(&q, &qd));
        let (a, b) = (xr4000::State::new(&q), g::State::new(&q));
        assert_eq!(a.c_pmm(&qd), b.c_pmm(&qd));
        assert_eq!(a.h_pm(), b.h_pm());
    }
    // The limits the controller's safe hold checks, through the trait.
    use mmgen_runtime::Model;
    assert_eq!(
        <xr4000::State as Model<7, 3, 4, 2>>::VELOCITY_LIMITS,
        g::VELOCITY_LIMITS
    );
    assert_eq!(
        <xr4000::State as Model<7, 3, 4, 2>>::ACCELERATION_LIMITS,
        g::ACCELERATION_LIMITS
    );
}

#[test]
fn inline_descriptions_expand_too() {
    // A 1-DoF slide carrying one link of 0.5 m: the tip's x is q1 + 0.5 cos q2 (frame 0 is the
    // world here, so the slide moves along z and the link turns in the x–y plane after the
    // slide's twist).
    let q = [0.3, 0.7];
    let x = two_link::forward_kinematics(&q);
    let j = two_link::jacobian(&q);
    assert_eq!(
        (two_link::N, two_link::P, two_link::M, two_link::TASK),
        (2, 1, 1, 2)
    );
    // Independent: differentiate the forward kinematics numerically.
    let h = 1e-6;
    for c in 0..2 {
        let (mut qp, mut qm) = (q, q);
        qp[c] += h;
        qm[c] -= h;
        let (xp, xm) = (
            two_link::forward_kinematics(&qp),
            two_link::forward_kinematics(&qm),
        );
        for r in 0..2 {
            assert!(((xp[r] - xm[r]) / (2.0 * h) - j[r][c]).abs() < 1e-8);
        }
    }
    assert!(x.iter().all(|v| v.is_finite()));
}
