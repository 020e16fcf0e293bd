//! `eqln-generated`: the built-in tasks' models, trained by eqln with the `default` preset
//! (`generated/models/*.json`), compiled to code by `eqln-export` and brought in with
//! `include!`. Each task has a module with
//!
//! * `f32_builtin`: single precision with built-in sin/cos/exp — no dependency at all, for
//!   `no_std` targets such as a Cortex-M4;
//! * `f64_builtin`: double precision with built-in math, also `no_std`;
//! * `f64_std` (with the `std` feature, on by default): double precision with std math.
//!
//! Each holds `traj(gamma, t)`, its exact time derivatives `traj_dt` and `traj_dt2`, and the
//! partially evaluated `Traj` (`Traj::new(&gamma)`, then `eval(t)` in the control loop), with
//! the task's domains as constants. The C versions are in `generated/c/`.
//!
//! The files are regenerated only on purpose: `EQLN_BLESS=1 cargo test golden`, and a test
//! checks that they equal a fresh export.

#![cfg_attr(not(feature = "std"), no_std)]
#![deny(missing_docs)]

macro_rules! task {
    ($(#[$doc:meta])* $task:ident, $f64:literal, $f64b:literal, $f32:literal) => {
        $(#[$doc])*
        pub mod $task {
            /// Double precision, std math.
            #[cfg(feature = "std")]
            pub mod f64_std {
                include!($f64);
            }
            /// Double precision, built-in math (no dependency, `no_std`).
            pub mod f64_builtin {
                include!($f64b);
            }
            /// Single precision, built-in math (no dependency, `no_std`).
            pub mod f32_builtin {
                include!($f32);
            }
        }
    };
}

task!(
    /// The toy task of the paper's §3.5 (`f(γ, t)`, one output).
    toy,
    "code/toy_f64_std.rs",
    "code/toy_f64_builtin.rs",
    "code/toy_f32_builtin.rs"
);
task!(
    /// Φ1, the paper's §4.1: reaching over an obstacle of variable height `g1`.
    phi1,
    "code/phi1_f64_std.rs",
    "code/phi1_f64_builtin.rs",
    "code/phi1_f32_builtin.rs"
);
task!(
    /// Φ2, the paper's §4.2: variable obstacle height `g1` and goal `g2`.
    phi2,
    "code/phi2_f64_std.rs",
    "code/phi2_f64_builtin.rs",
    "code/phi2_f32_builtin.rs"
);
task!(
    /// Φ3, the paper's §4.3: variable height `g1`, goal `g2` and obstacle position `g3`.
    phi3,
    "code/phi3_f64_std.rs",
    "code/phi3_f64_builtin.rs",
    "code/phi3_f32_builtin.rs"
);
task!(
    /// Φ4, the paper's §4.4: opening boxes of size `g`.
    phi4,
    "code/phi4_f64_std.rs",
    "code/phi4_f64_builtin.rs",
    "code/phi4_f32_builtin.rs"
);
